// A foreign participant on a run's DDS domain: it knows only the wire contract (the bus built
// from idl/farm.idl) and what it can read on the domain (the run id, from Announce). During a
// farm run it writes a FarmReference for turbine 1 with no thrust limit, TurbineCommands for
// turbine 1 (pitch 0, torque 0), StatusRecords that claim a whole step, and a Stop of the run.
// Every one must be rejected as a foreign writer's (docs/protocol.md, "Who may write what"):
// the run completes, a lock-step run computes bit for bit what the in-process run does, each
// participant counts exactly what it was sent, and the logs name the foreign writer's GUID.
// Also: a loopback service listens on 127.0.0.1 only, on both vendors.
//
// Every run leases its own DDS domain; every child is killed and reaped whatever the outcome.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "process_harness.h"
#include "transport/bus.h"
#include "transport/domain_lease.h"

namespace fs = std::filesystem;
namespace tr = farm::transport;
using farm::test::ChildRun;
using Clock = std::chrono::steady_clock;

namespace {

std::string bin(const std::string& name) {
  return (fs::path(FARMSIM_EXE).parent_path() / name).string();
}

// farm_row3_quick (3 turbines), longer, so that the run is still stepping while the foreign
// participant discovers it and writes.
fs::path row3(const fs::path& dir, double duration_s, const std::string& base) {
  const auto p = farm::test::scenario_copy(base, dir, "row3.yaml");
  std::string text = farm::test::read_file(p);
  const auto at = text.find("duration_s: ");
  const auto end = text.find('\n', at);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, end - at, "duration_s: " + std::to_string(duration_s));
  farm::test::write_file(p, text);
  return p;
}

// The number of foreign samples of each kind the intruder writes.
constexpr int kReferences = 40;  // effective at 40 consecutive steps: one of them is genuine's
constexpr int kCommands = 20;
constexpr int kStatusRecords = 20;

struct Sent {
  // Kept until the run ends: its TurbineStatus reader is matched by every agent, and a reader
  // that disappears without its dispose reaching them (Fast DDS 2.9 from a Cyclone
  // participant) would stay matched for the hour's lease and fill their writers' histories.
  std::unique_ptr<tr::Bus> bus;
  std::string participant;  // the intruder's GUID prefix, as the logs write it
  std::string run_id;       // read from the run's Announce
  long at_step = -1;        // the step the run was at when it wrote
  std::size_t stop_readers = 0;
  bool status_records = false;
};

// The foreign participant: discovers the run, waits until it is past step 100 and every reader
// it writes to has matched it, then writes everything and waits until it is acknowledged.
Sent intrude(tr::Vendor vendor, int domain, bool real_time, std::size_t processes, ChildRun& run) {
  tr::BusOptions o;
  o.vendor = vendor;
  o.domain_id = domain;
  o.participant_name = "intruder";
  o.real_time = real_time;  // the run's QoS, or the durabilities do not match
  Sent sent;
  sent.bus = tr::make_bus(o);
  auto& bus = sent.bus;
  sent.participant = tr::to_string(bus->local_participant());
  bus->subscribe(tr::Topic::kAnnounce);
  bus->subscribe(tr::Topic::kTurbineStatus);
  bus->advertise(tr::Topic::kTurbineCommand);
  bus->advertise(tr::Topic::kFarmReference);
  bus->advertise(tr::Topic::kStop);
  sent.status_records = !real_time;  // real time has no StatusRecord reader
  if (sent.status_records) bus->advertise(tr::Topic::kStatusRecord);
  // Generous, for a loaded machine; a run that ends before ends the wait.
  const auto deadline = Clock::now() + std::chrono::seconds(600);
  while (run.running() && Clock::now() < deadline) {
    bus->wait(std::chrono::milliseconds(100));
    for (const auto& a : bus->take<tr::Announce>())
      if (!a.run_id.empty()) sent.run_id = a.run_id;
    for (const auto& s : bus->take<tr::TurbineStatus>())
      sent.at_step = std::max<long>(sent.at_step, s.step);
    if (!sent.run_id.empty() && sent.at_step >= 100 &&
        bus->matched_readers(tr::Topic::kTurbineCommand) >= 1 &&
        bus->matched_readers(tr::Topic::kFarmReference) >= 3 &&
        bus->matched_readers(tr::Topic::kStop) >= processes &&
        (!sent.status_records || bus->matched_readers(tr::Topic::kStatusRecord) >= 1))
      break;
  }
  if (!run.running() || sent.run_id.empty() || sent.at_step < 100) return sent;
  sent.stop_readers = bus->matched_readers(tr::Topic::kStop);
  const std::int64_t k = sent.at_step + 200;
  const double inf = std::numeric_limits<double>::infinity();
  // No thrust limit for turbine 1, from 40 consecutive steps on: the genuine reference due in
  // that window would have been "a second sample for this step".
  for (int i = 0; i < kReferences; ++i)
    bus->publish(tr::FarmReference{1, sent.at_step, k + i, 10e6, inf, 1});
  for (int i = 0; i < kCommands; ++i) bus->publish(tr::TurbineCommand{1, k + i, 0.0, 0.0});
  if (sent.status_records) {
    for (int i = 0; i < kStatusRecords; ++i) {
      tr::StatusRecord rec;
      rec.block = 0;
      rec.step = k + i;
      rec.count = 3;
      for (std::uint16_t j = 0; j < 3; ++j) {
        rec.statuses[j].turbine_id = static_cast<std::uint16_t>(j + 1);
        rec.statuses[j].step = k + i;
        rec.statuses[j].power_w = 1e9;
        rec.statuses[j].thrust_limit_n = inf;
      }
      bus->publish(rec);
    }
  }
  tr::Stop stop;
  stop.run_id = sent.run_id;
  stop.step = sent.at_step;
  stop.reason_code = tr::StopReason::kFailed;
  stop.reason = "stopped by the intruder";
  bus->publish(stop);
  for (auto t : {tr::Topic::kFarmReference, tr::Topic::kTurbineCommand, tr::Topic::kStop,
                 tr::Topic::kStatusRecord})
    EXPECT_TRUE(bus->wait_acknowledged(t, std::chrono::seconds(30))) << tr::topic_name(t);
  return sent;
}

// The foreign-writer count of a participant in summary.json's rejected_samples.
long foreign_of(const nlohmann::json& rejected, const std::string& role, int turbine = 0) {
  for (const auto& p : rejected["by_participant"]) {
    if (p["role"] != role) continue;
    if (role == "agent" && p["turbine"] != turbine) continue;
    return p["foreign_writer"].get<long>();
  }
  ADD_FAILURE() << "no " << role << " " << turbine << " in " << rejected.dump();
  return -1;
}

class ForeignWriters : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = info->name();
    for (auto& c : name_)
      if (c == '/') c = '_';
    dir_ = farm::test::temp_dir("security_" + name_);
    run_id_ = "s" + std::to_string(::getpid()) + "-" + name_.substr(0, 24);
    lease_.emplace(farm::transport::DomainLease::acquire(
        farm::transport::kTestDomainFirst, farm::transport::kTestDomainLast, ::getpid() + 13));
  }
  void TearDown() override {
    EXPECT_TRUE(farm::test::processes_with(run_id_).empty()) << "orphans of run " << run_id_;
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::unique_ptr<ChildRun> farmsim(const fs::path& scenario, const fs::path& out,
                                    std::vector<std::string> extra) {
    std::vector<std::string> argv = {FARMSIM_EXE, "run",        scenario.string(),
                                     "--out",     out.string(), "--no-plots",
                                     "--quiet",   "--run-id",   run_id_};
    // --domain is an option of runs over DDS only; the in-process reference is refused it.
    const bool in_process = std::find(extra.begin(), extra.end(), "inproc") != extra.end();
    if (!in_process) argv.insert(argv.end(), {"--domain", std::to_string(lease_->id())});
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildRun>(argv, out.string() + ".out");
  }

  std::string name_, run_id_;
  fs::path dir_;
  std::optional<farm::transport::DomainLease> lease_;
};

struct Mix {
  const char* run;      // farmsim run --dds
  tr::Vendor intruder;  // the foreign participant's vendor
};

void PrintTo(const Mix& m, std::ostream* os) {
  *os << m.run << " run, " << tr::to_string(m.intruder) << " intruder";
}

class LockStepForgeries : public ForeignWriters, public ::testing::WithParamInterface<Mix> {};

}  // namespace

// Lock-step: every forgery is rejected, counted where it landed, logged with the intruder's
// GUID, and the results are the in-process run's bit for bit.
TEST_P(LockStepForgeries, AreRejectedCountedLoggedAndChangeNothing) {
  const fs::path scenario = row3(dir_, 400, "farm_row3_quick.yaml");
  auto plain = farmsim(scenario, dir_ / "plain", {"--transport", "inproc"});
  ASSERT_EQ(plain->wait(), 0) << plain->output();
  const auto plain_hash =
      farm::test::read_json(dir_ / "plain" / "manifest.json")["output_hash"].get<std::string>();

  auto run = farmsim(scenario, dir_ / "attacked", {"--dds", GetParam().run});
  // The plant, three agents, the farm controller and the recorder read Stop.
  const Sent sent = intrude(GetParam().intruder, lease_->id(), false, 6, *run);
  ASSERT_EQ(sent.run_id, run_id_) << run->output();
  ASSERT_GE(sent.at_step, 100) << run->output();
  ASSERT_EQ(run->wait(), 0) << run->output();

  const auto out = dir_ / "attacked";
  const auto manifest = farm::test::read_json(out / "manifest.json");
  const auto summary = farm::test::read_json(out / "summary.json");
  EXPECT_EQ(manifest["output_hash"].get<std::string>(), plain_hash);
  const auto& r = summary["rejected_samples"];
  // Each reader of a forgery counts it once; the Stop once at each of the six.
  EXPECT_EQ(foreign_of(r, "agent", 1), kReferences + 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "agent", 2), 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "agent", 3), 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "plant"), kCommands + 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "farm_controller"), 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "recorder"), kStatusRecords + 1) << r.dump(1);
  EXPECT_EQ(r["foreign_writer"], kReferences + kCommands + kStatusRecords + 6) << r.dump(1);
  EXPECT_EQ(r["total"], r["foreign_writer"]) << r.dump(1);
  // The logs name the foreign writer by its GUID prefix, and say it announced nothing.
  const std::string agent1 = farm::test::read_file(out / "logs" / "agent_1.log");
  const std::string plant = farm::test::read_file(out / "logs" / "plant.log");
  for (const auto* log : {&agent1, &plant}) {
    EXPECT_NE(log->find("foreign writer: writer " + sent.participant), std::string::npos)
        << sent.participant << "\n"
        << *log;
    EXPECT_NE(log->find("announced nothing"), std::string::npos) << *log;
  }
  EXPECT_NE(agent1.find("rejected farm/FarmReference for turbine 1"), std::string::npos) << agent1;
  EXPECT_NE(plant.find("rejected farm/TurbineCommand for turbine 1"), std::string::npos) << plant;
  EXPECT_NE(plant.find("rejected farm/Stop"), std::string::npos) << plant;
  EXPECT_NE(run->output().find("rejected farm/StatusRecord block 0"), std::string::npos)
      << run->output();
  EXPECT_EQ(run->output().find("stopped by the intruder"), std::string::npos) << run->output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, LockStepForgeries,
                         ::testing::Values(Mix{"cyclone", tr::Vendor::kFast},
                                           Mix{"fast", tr::Vendor::kCyclone},
                                           Mix{"mixed", tr::Vendor::kCyclone}),
                         [](const auto& info) {
                           return std::string(info.param.run) + "_run_" +
                                  std::string(tr::to_string(info.param.intruder)) + "_intruder";
                         });

// Real time: the same forgeries (no StatusRecord: real time has none) are rejected and counted;
// the run completes and no forged reference reaches agent 1.
TEST_F(ForeignWriters, RealTimeForgeriesAreRejectedAndCounted) {
  const fs::path scenario = row3(dir_, 20, "farm_row3_faults.yaml");
  auto run = farmsim(scenario, dir_ / "attacked", {"--dds", "cyclone", "--real-time"});
  const Sent sent = intrude(tr::Vendor::kFast, lease_->id(), true, 6, *run);
  ASSERT_EQ(sent.run_id, run_id_) << run->output();
  ASSERT_GE(sent.at_step, 100) << run->output();
  ASSERT_EQ(run->wait(), 0) << run->output();
  const auto out = dir_ / "attacked";
  const auto summary = farm::test::read_json(out / "summary.json");
  const auto& r = summary["rejected_samples"];
  EXPECT_EQ(foreign_of(r, "agent", 1), kReferences + 1) << r.dump(1);
  // The plant reads the commands; so does the real-time recorder, to list the late ones.
  EXPECT_EQ(foreign_of(r, "plant"), kCommands + 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "recorder"), kCommands + 1) << r.dump(1);
  EXPECT_EQ(foreign_of(r, "farm_controller"), 1) << r.dump(1);
  const std::string agent1 = farm::test::read_file(out / "logs" / "agent_1.log");
  EXPECT_NE(agent1.find("foreign writer: writer " + sent.participant), std::string::npos) << agent1;
  EXPECT_EQ(summary["real_time"]["safe_mode_entries"], 0) << summary["real_time"].dump(1);
}

// ---- exposure -----------------------------------------------------------------------------

namespace {

// The local IPv4 addresses of the UDP sockets that process `pid` owns, as "a.b.c.d:port"
// (what `ss -lunp` lists: /proc/net/udp's sockets whose inode is one of the process's fds).
std::vector<std::string> udp_sockets_of(int pid) {
  std::set<std::string> inodes;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const auto target = fs::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> out;
  std::istringstream in(farm::test::read_file("/proc/net/udp"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string slot, local, remote, state, queues, timer, retr, uid, timeout, inode;
    f >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (!inodes.count(inode)) continue;
    const unsigned long addr = std::stoul(local.substr(0, 8), nullptr, 16);  // little-endian
    const unsigned long port = std::stoul(local.substr(9), nullptr, 16);
    char text[32];
    std::snprintf(text, sizeof text, "%lu.%lu.%lu.%lu:%lu", addr & 0xff, (addr >> 8) & 0xff,
                  (addr >> 16) & 0xff, addr >> 24, port);
    out.emplace_back(text);
  }
  return out;
}

class LoopbackExposure : public ForeignWriters,
                         public ::testing::WithParamInterface<const char*> {};

}  // namespace

// A service started with --network loopback (the default) binds every UDP socket to 127.0.0.1,
// none to 0.0.0.0 or a multicast group, so no other host reaches it. (Cyclone DDS 0.10 alone
// binds its receive sockets to 0.0.0.0; Fast DDS alone listens on the SPDP multicast group.)
TEST_P(LoopbackExposure, AServiceListensOnLoopbackOnly) {
  const auto scenario = farm::test::config("scenarios/farm_row3_quick.yaml");
  ChildRun agent({bin("turbine_agent"), "--scenario", scenario.string(), "--turbine-id", "1",
                  "--dds", GetParam(), "--domain", std::to_string(lease_->id()), "--run-id",
                  run_id_, "--network", "loopback", "--start-timeout-s", "60"},
                 dir_ / "agent.log");
  // Its participant exists once it announces itself: its sockets are open.
  std::vector<std::string> sockets;
  for (int i = 0; i < 300 && agent.running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    sockets = udp_sockets_of(agent.pid());
    if (sockets.size() >= 2) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // every socket of the domain
  sockets = udp_sockets_of(agent.pid());
  ASSERT_GE(sockets.size(), 2u) << agent.output();
  for (const auto& s : sockets) EXPECT_EQ(s.rfind("127.0.0.1:", 0), 0u) << s;
  agent.signal(SIGTERM);
  EXPECT_EQ(agent.wait(std::chrono::seconds(30)), 130) << agent.output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, LoopbackExposure, ::testing::Values("cyclone", "fast"));
