// The multi-process co-simulation over DDS: bit-identity with the in-process run for
// every vendor mix and under CPU load, failures that end the run with a clear message and no
// orphan, bad samples rejected and counted, and two runs at once. Every farmsim run leases its
// own DDS domain; each test uses its own run id and results folders.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "farmsim/lib/cosim/launcher.h"
#include "process_harness.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/domain_lease.h"

namespace fs = std::filesystem;
using farm::test::ChildRun;

namespace {

std::string farmsim() {
  return FARMSIM_EXE;
}

struct RunOutcome {
  int exit_code = -1;
  std::string output;
  nlohmann::json manifest;
  nlohmann::json summary;
};

RunOutcome run_farmsim(const fs::path& scenario, const fs::path& out,
                       std::vector<std::string> extra, const std::string& run_id) {
  std::vector<std::string> argv = {farmsim(), "run",        scenario.string(),
                                   "--out",   out.string(), "--no-plots",
                                   "--quiet", "--run-id",   run_id};
  argv.insert(argv.end(), extra.begin(), extra.end());
  // The output file beside the results folder ("x.out" for x and for x/).
  const fs::path folder = out.has_filename() ? out : out.parent_path();
  ChildRun child(argv, folder.string() + ".out");
  RunOutcome r;
  r.exit_code = child.wait();
  r.output = child.output();
  if (fs::exists(out / "manifest.json")) r.manifest = farm::test::read_json(out / "manifest.json");
  if (fs::exists(out / "summary.json")) r.summary = farm::test::read_json(out / "summary.json");
  return r;
}

std::string hash_of(const RunOutcome& r) {
  return r.manifest.is_null() ? "" : r.manifest["output_hash"].get<std::string>();
}

// A short copy of the thrust-limited row (T1 derated at 300 s, limited from 600 s), for the tests
// that are about the protocol rather than the physics.
fs::path short_row(const fs::path& dir, double duration_s, double limit_from_s) {
  auto p = farm::test::scenario_copy("farm_row5_derate_upstream.yaml", dir, "row.yaml");
  std::string text = farm::test::read_file(p);
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto pos = text.find(a);
    ASSERT_NE(pos, std::string::npos) << a;
    text.replace(pos, a.size(), b);
  };
  replace("duration_s: 900", "duration_s: " + std::to_string(duration_s));
  replace("times_s: [300]", "times_s: [" + std::to_string(limit_from_s / 2) + "]");
  replace("thrust_limit_from_s: 600", "thrust_limit_from_s: " + std::to_string(limit_from_s));
  farm::test::write_file(p, text);
  return p;
}

// Shell scripts in dir/services standing in for the three services: each runs `command` and
// exits 3. FARM_SERVICE_DIR points farmsim at them.
fs::path stand_in_services(const fs::path& dir, const std::string& command) {
  const fs::path services = dir / "services";
  fs::create_directories(services);
  for (const char* name : {"farm_plant", "turbine_agent", "farm_controller"}) {
    farm::test::write_file(services / name, "#!/bin/sh\n" + command + "\nexit 3\n");
    fs::permissions(services / name, fs::perms::owner_all, fs::perm_options::add);
  }
  return services;
}

class Cosim : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = std::string(info->name());
    dir_ = farm::test::temp_dir("cosim_" + name_);
    run_id_ = "t" + std::to_string(::getpid()) + "-" + name_.substr(0, 30);
  }
  void TearDown() override {
    // No process of the run is left, whatever happened.
    EXPECT_TRUE(farm::test::processes_with(run_id_).empty()) << "orphans of run " << run_id_;
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string name_, run_id_;
  fs::path dir_;
};

}  // namespace

// ---- bit-identity -----------------------------------------------------------------------------

TEST_F(Cosim, ThrustLimitedRowIsBitIdenticalInProcessAndOverEveryVendorMix) {
  const fs::path scenario = farm::test::config("scenarios/farm_row5_derate_upstream.yaml");
  const RunOutcome inproc =
      run_farmsim(scenario, dir_ / "inproc", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.output;
  for (const std::string vendor : {"cyclone", "fast", "mixed"}) {
    const RunOutcome dds =
        run_farmsim(scenario, dir_ / vendor, {"--dds", vendor}, run_id_ + vendor);
    ASSERT_EQ(dds.exit_code, 0) << vendor << ": " << dds.output;
    EXPECT_EQ(hash_of(dds), hash_of(inproc)) << vendor;
    EXPECT_EQ(dds.manifest["transport"], "dds");
    EXPECT_TRUE(dds.manifest["complete"].get<bool>());
    // Every process is in the manifest with its vendor and its own fixed DDS participant index
    // (launcher.h, ParticipantSlots); mixed really mixes.
    std::set<std::string> vendors;
    std::set<int> indices;
    std::size_t agents = 0;
    for (const auto& p : dds.manifest["processes"]) {
      vendors.insert(p["vendor"].get<std::string>());
      if (p["participant_index"].is_number()) indices.insert(p["participant_index"].get<int>());
      agents += p["role"] == "agent";
      if (p["role"] != "recorder") {
        EXPECT_EQ(p["exit"], "exit 0") << p.dump();
        // From the child's exit (wait4's ru_maxrss): a DDS service holds some 20 MiB.
        EXPECT_GT(p["peak_rss_kib"].get<long>(), 4096) << p.dump();
        EXPECT_LT(p["peak_rss_kib"].get<long>(), 1024 * 1024) << p.dump();
      }
    }
    EXPECT_EQ(agents, 5u);
    EXPECT_EQ(dds.manifest["processes"].size(), 8u);  // recorder, plant, 5 agents, farm controller
    EXPECT_EQ(indices.size(), 8u) << "participant indices missing or shared";
    if (vendor == "mixed") {
      EXPECT_EQ(vendors, (std::set<std::string>{"cyclone", "fast"}));
    } else {
      EXPECT_EQ(vendors, std::set<std::string>{vendor});
    }
    EXPECT_EQ(dds.summary["rejected_samples"]["total"], 0);
    // The recorder left the DDS domain once every service had the Stop.
    EXPECT_TRUE(dds.manifest["run"]["stop_acknowledged"].get<bool>()) << vendor;
  }
}

TEST_F(Cosim, BitIdenticalWithACpuHogBesideIt) {
  const fs::path scenario = farm::test::config("scenarios/farm_row5_derate_upstream.yaml");
  const RunOutcome inproc =
      run_farmsim(scenario, dir_ / "inproc", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.output;
  // Two busy loops, one per core: the services are preempted all the time.
  ChildRun hog1({"/bin/sh", "-c", "while :; do :; done"}, dir_ / "hog1.out");
  ChildRun hog2({"/bin/sh", "-c", "while :; do :; done"}, dir_ / "hog2.out");
  const RunOutcome dds = run_farmsim(scenario, dir_ / "mixed", {"--dds", "mixed"}, run_id_ + "m");
  ASSERT_EQ(dds.exit_code, 0) << dds.output;
  EXPECT_EQ(hash_of(dds), hash_of(inproc));
}

// The interop matrix (after the OMG DDS-RTPS interoperability suite): each role on each vendor.
TEST_F(Cosim, InteropMatrixPlantAndAgentsOnDifferentVendors) {
  const fs::path scenario = short_row(dir_, 120, 60);
  const RunOutcome inproc =
      run_farmsim(scenario, dir_ / "inproc", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.output;
  const std::vector<std::vector<std::string>> matrix = {
      {"--dds", "fast"},
      {"--dds", "cyclone"},
      {"--dds-plant", "fast", "--dds-agents", "cyclone", "--dds-farm-controller", "fast",
       "--dds-recorder", "cyclone"},
      {"--dds-plant", "cyclone", "--dds-agents", "fast", "--dds-farm-controller", "cyclone",
       "--dds-recorder", "fast"},
      {"--dds-plant", "fast", "--dds-agents", "fast", "--dds-farm-controller", "cyclone",
       "--dds-recorder", "cyclone"}};
  for (std::size_t i = 0; i < matrix.size(); ++i) {
    const RunOutcome dds = run_farmsim(scenario, dir_ / ("m" + std::to_string(i)), matrix[i],
                                       run_id_ + std::to_string(i));
    ASSERT_EQ(dds.exit_code, 0) << i << ": " << dds.output;
    EXPECT_EQ(hash_of(dds), hash_of(inproc)) << "combination " << i;
    for (const auto& p : dds.manifest["processes"]) {
      if (p["role"] == "plant") {
        EXPECT_EQ(p["vendor"], matrix[i][1]);
      }
      if (p["role"] == "agent" && matrix[i].size() > 2) {
        EXPECT_EQ(p["vendor"], matrix[i][3]);
      }
    }
  }
}

// The farm controller's dispatch (every M = 20 steps, references effective the step
// after, FarmStatus to the recorder) gives the in-process result over both vendors.
TEST_F(Cosim, FarmControllerScenarioIsBitIdenticalOverBothVendors) {
  auto scenario = farm::test::scenario_copy("farm_row5_damaged_upstream.yaml", dir_, "fc.yaml");
  std::string text = farm::test::read_file(scenario);
  for (auto [a, b] : {std::pair<std::string, std::string>{"duration_s: 1200", "duration_s: 300"},
                      {"from_s: 600", "from_s: 150"}}) {
    const auto pos = text.find(a);
    ASSERT_NE(pos, std::string::npos) << a;
    text.replace(pos, a.size(), b);
  }
  farm::test::write_file(scenario, text);
  const RunOutcome inproc =
      run_farmsim(scenario, dir_ / "inproc", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.output;
  ASSERT_TRUE(inproc.summary["farm"].contains("power_rmse_MW"));
  for (const std::string vendor : {"cyclone", "fast"}) {
    const RunOutcome dds =
        run_farmsim(scenario, dir_ / vendor, {"--dds", vendor}, run_id_ + vendor);
    ASSERT_EQ(dds.exit_code, 0) << vendor << ": " << dds.output;
    EXPECT_EQ(hash_of(dds), hash_of(inproc)) << vendor;
    EXPECT_EQ(dds.summary["farm"]["power_rmse_MW"], inproc.summary["farm"]["power_rmse_MW"]);
    EXPECT_EQ(dds.summary["farm"]["available_at_start_MW"],
              inproc.summary["farm"]["available_at_start_MW"]);
  }
}

// ---- failures ---------------------------------------------------------------------------------

TEST_F(Cosim, AnAgentThatNeverStartsFailsTheRunNamingIt) {
  const fs::path scenario = short_row(dir_, 60, 30);
  const RunOutcome r = run_farmsim(scenario, dir_ / "out",
                                   {"--external", "agent:3", "--start-timeout-s", "8"}, run_id_);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("agent of turbine 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing at start"), std::string::npos) << r.output;
  ASSERT_FALSE(r.manifest.is_null()) << r.output;
  EXPECT_FALSE(r.manifest["complete"].get<bool>());
  EXPECT_NE(r.manifest["failure"].get<std::string>().find("turbine 3"), std::string::npos);
  for (const auto& p : r.manifest["processes"]) {
    if (p["role"] != "recorder") {
      EXPECT_FALSE(p["exit"].get<std::string>().empty()) << p.dump();
    }
  }
}

// The services start with their standard streams only: none inherits the launcher's DDS
// sockets (the recorder's bus exists before the children start). Stand-in services list their
// open descriptors and exit, which fails the run at once.
TEST_F(Cosim, ServicesInheritNoSocketOfTheLauncher) {
  const fs::path services = stand_in_services(dir_, "ls -l /proc/$$/fd");
  ::setenv("FARM_SERVICE_DIR", services.c_str(), 1);
  const RunOutcome r = run_farmsim(short_row(dir_, 60, 30), dir_ / "out", {}, run_id_);
  ::unsetenv("FARM_SERVICE_DIR");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  std::size_t logs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out" / "logs")) {
    std::istringstream listing(farm::test::read_file(e.path()));
    std::string line;
    std::size_t descriptors = 0;
    while (std::getline(listing, line)) {
      const auto arrow = line.find(" -> ");
      if (arrow == std::string::npos) continue;
      ++descriptors;
      const auto name_at = line.rfind(' ', arrow - 1) + 1;
      const int fd = std::atoi(line.c_str() + name_at);
      if (fd >= 3) {
        EXPECT_EQ(line.find("socket:"), std::string::npos) << e.path() << ": " << line;
      }
    }
    EXPECT_GE(descriptors, 3u) << e.path() << " lists no descriptors";
    ++logs;
  }
  EXPECT_EQ(logs, 7u) << "plant, 5 agents, farm controller";
}

namespace {

// Services that print their niceness and exit, for the tests of --agent-nice; FARM_SERVICE_DIR
// points farmsim at them.
fs::path services_printing_their_nice(const fs::path& dir) {
  return stand_in_services(dir, "echo \"nice $(nice)\"");
}

// Log file name -> the first line of that log ("nice N").
std::map<std::string, std::string> niceness_in_logs(const fs::path& out) {
  std::map<std::string, std::string> nice_of;
  for (const auto& e : fs::directory_iterator(out / "logs")) {
    const std::string text = farm::test::read_file(e.path());
    nice_of[e.path().filename().string()] = text.substr(0, text.find('\n'));
  }
  return nice_of;
}

std::string nice_text(int increment) {
  errno = 0;
  const int own = ::getpriority(PRIO_PROCESS, 0);
  EXPECT_EQ(errno, 0);
  return "nice " + std::to_string(std::min(own + increment, 19));
}

bool is_agent_log(const std::string& log) {
  return log.rfind("agent", 0) == 0;
}

}  // namespace

// The agents run below the CPU priority of the plant and the farm controller (and of the
// recorder, farmsim itself), by --agent-nice (default kDefaultAgentNice); 0 keeps them equal.
TEST_F(Cosim, AgentsRunAtALowerCpuPriorityThanTheServicesTheyShare) {
  const fs::path services = services_printing_their_nice(dir_);
  ::setenv("FARM_SERVICE_DIR", services.c_str(), 1);
  const fs::path row = short_row(dir_, 60, 30);
  const RunOutcome lowered = run_farmsim(row, dir_ / "lowered", {}, run_id_);
  const RunOutcome equal = run_farmsim(row, dir_ / "equal", {"--agent-nice", "0"}, run_id_);
  const RunOutcome refused = run_farmsim(row, dir_ / "refused", {"--agent-nice", "20"}, run_id_);
  ::unsetenv("FARM_SERVICE_DIR");
  EXPECT_EQ(lowered.exit_code, 1) << lowered.output;
  EXPECT_EQ(equal.exit_code, 1) << equal.output;
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--agent-nice"), std::string::npos) << refused.output;

  const auto lowered_nice = niceness_in_logs(dir_ / "lowered");
  ASSERT_EQ(lowered_nice.size(), 7u) << "plant, 5 agents, farm controller";
  for (const auto& [log, nice] : lowered_nice)
    EXPECT_EQ(nice, nice_text(is_agent_log(log) ? farm::sim::kDefaultAgentNice : 0)) << log;
  const auto equal_nice = niceness_in_logs(dir_ / "equal");
  ASSERT_EQ(equal_nice.size(), 7u);
  for (const auto& [log, nice] : equal_nice) EXPECT_EQ(nice, nice_text(0)) << log;
}

// Secured with each RTPS message protected (security init's default), a farm with Fast DDS
// processes keeps the agents at the hubs' priority unless --agent-nice says otherwise (Fast DDS
// 2.9.1's flaw, docs/security.md, "Vendors"); a Cyclone farm lowers them.
TEST_F(Cosim, SecuredFastDdsFarmsKeepTheAgentsAtTheHubsPriorityUnlessAsked) {
  const fs::path row = short_row(dir_, 60, 30);
  ChildRun init({farmsim(), "security", "init", (dir_ / "sec").string(), row.string()},
                (dir_ / "init.out").string());
  ASSERT_EQ(init.wait(std::chrono::seconds(120)), 0) << init.output();
  const fs::path services = services_printing_their_nice(dir_);
  ::setenv("FARM_SERVICE_DIR", services.c_str(), 1);
  const auto secured = [&](const char* name, std::vector<std::string> options) {
    for (const char* o : {"--secure", "--security"}) options.emplace_back(o);
    options.push_back((dir_ / "sec").string());
    const RunOutcome r = run_farmsim(row, dir_ / name, options, run_id_);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    return niceness_in_logs(dir_ / name);
  };
  const auto fast = secured("fast", {"--dds", "fast"});
  const auto asked = secured("asked", {"--dds", "fast", "--agent-nice", "3"});
  const auto cyclone = secured("cyclone", {"--dds", "cyclone"});
  ::unsetenv("FARM_SERVICE_DIR");
  EXPECT_EQ(fast.size(), 7u);
  for (const auto& [log, nice] : fast) EXPECT_EQ(nice, nice_text(0)) << log;
  EXPECT_EQ(asked.size(), 7u);
  for (const auto& [log, nice] : asked)
    EXPECT_EQ(nice, nice_text(is_agent_log(log) ? 3 : 0)) << log;
  EXPECT_EQ(cyclone.size(), 7u);
  for (const auto& [log, nice] : cyclone)
    EXPECT_EQ(nice, nice_text(is_agent_log(log) ? farm::sim::kDefaultAgentNice : 0)) << log;
}

// The services log into a fresh folder of farmsim's while the run goes on, never into a user's
// folder named like the results folder's logs; the logs end up inside the results.
TEST_F(Cosim, AUserFolderNamedLikeTheLogFolderIsLeftAlone) {
  const fs::path mine = dir_ / "out.logs" / "thesis.txt";
  fs::create_directories(mine.parent_path());
  farm::test::write_file(mine, "three years of work\n");
  const RunOutcome r = run_farmsim(short_row(dir_, 60, 30), dir_ / "out", {}, run_id_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(mine)) << "the user's folder was removed";
  EXPECT_EQ(farm::test::read_file(mine), "three years of work\n");
  EXPECT_TRUE(fs::is_directory(dir_ / "out" / "logs"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().filename().string().rfind(".out.logs-", 0), 0u)
        << "farmsim's own log folder was left behind: " << e.path();
}

TEST_F(Cosim, AnAgentKilledMidRunFailsTheRunNamingTurbineAndStep) {
  const fs::path scenario = short_row(dir_, 60, 30);
  // --out with a trailing slash: the logs still go beside the results folder while the run
  // goes on, not into it.
  const RunOutcome r =
      run_farmsim(scenario, dir_ / "out" / "", {"--inject-agent-crash", "2:300"}, run_id_);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("agent of turbine 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("signal 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at step 300"), std::string::npos) << r.output;
  ASSERT_FALSE(r.manifest.is_null());
  EXPECT_FALSE(r.manifest["complete"].get<bool>());
  // What was recorded before the failure is kept: steps 0..299.
  EXPECT_EQ(r.summary["steps_recorded"], 300);
  // The failure names the agent's log where it ends up, in the results folder.
  const auto failure = r.manifest["failure"].get<std::string>();
  const fs::path log = fs::absolute(dir_ / "out" / "logs" / "agent_2.log").lexically_normal();
  EXPECT_NE(failure.find("its log: " + log.string()), std::string::npos) << failure;
  EXPECT_NE(r.output.find("its log: " + log.string()), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(log)) << log;
  // Nothing printed names the folder the logs were in while the run went on.
  const std::string staging = (dir_ / "out.logs").string();
  EXPECT_EQ(r.output.find(staging), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.logs"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".logs"));
}

// A service that dies after the Stop (as Debian's Fast DDS 2.9.1 can abort one while many
// participants leave) takes nothing with it: the recorder had every sample. The run is complete,
// and farmsim says who ended how, naming the log.
TEST_F(Cosim, AnAgentAbortingAsItLeavesLeavesTheRunCompleteAndIsNamed) {
  const fs::path scenario = short_row(dir_, 20, 10);
  const RunOutcome r = run_farmsim(scenario, dir_ / "out",
                                   {"--dds", "fast", "--inject-agent-crash", "3:leave"}, run_id_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ASSERT_FALSE(r.manifest.is_null()) << r.output;
  EXPECT_TRUE(r.manifest["complete"].get<bool>());
  EXPECT_EQ(r.summary["steps_recorded"], 401);  // steps 0..400
  const fs::path log = fs::absolute(dir_ / "out" / "logs" / "agent_3.log").lexically_normal();
  EXPECT_NE(r.output.find("agent_3 (pid "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ended with signal 6 (Aborted); its log: " + log.string()),
            std::string::npos)
      << r.output;
  EXPECT_NE(farm::test::read_file(log).find("fault injection: aborting instead of leaving"),
            std::string::npos);
  std::size_t aborted = 0;
  for (const auto& p : r.manifest["processes"]) {
    if (p["role"] == "recorder") continue;
    const bool is_t3 = p["role"] == "agent" && p["turbine"] == 3;
    EXPECT_EQ(p["exit"], is_t3 ? "signal 6 (Aborted)" : "exit 0") << p.dump();
    aborted += is_t3;
  }
  EXPECT_EQ(aborted, 1u);
}

// An error in the recorder itself (not a failed run, which returns) stops every child before it
// reaches the caller: none is left running (TearDown), and the signal thread lets go of the bus.
TEST_F(Cosim, AnErrorInTheRecorderStopsEveryChild) {
  const fs::path scenario = short_row(dir_, 60, 30);
  farm::sim::LaunchOptions o;
  o.run_id = run_id_;
  o.log_dir = dir_ / "logs";
  o.service_dir = fs::path(farmsim()).parent_path();
  const auto s = farm::sim::load_farm_scenario(scenario);
  farm::transport::lockstep::ShutdownSignals signals;
  bool thrown = false;
  try {
    farm::sim::launch_and_record(
        s, scenario, o,
        [](long k, long) {
          if (k == 100) throw std::runtime_error("progress display failed");
        },
        &signals);
  } catch (const std::runtime_error& e) {
    thrown = std::string(e.what()) == "progress display failed";
  }
  EXPECT_TRUE(thrown) << "the callback's error reaches the caller";
  EXPECT_TRUE(farm::test::processes_with(run_id_).empty()) << "children left running";
}

TEST_F(Cosim, AnAgentSilentMidRunTimesOutNamingTurbineAndStep) {
  // Agent 4 is started by the test (not a child of farmsim, so only the timeout can see it go).
  const fs::path scenario = short_row(dir_, 60, 30);
  const auto lease = farm::transport::DomainLease::acquire(
      farm::transport::kTestDomainFirst, farm::transport::kTestDomainLast, ::getpid());
  const std::string domain = std::to_string(lease.id());
  ChildRun agent({fs::path(farmsim()).parent_path() / "turbine_agent", "--scenario",
                  scenario.string(), "--turbine-id", "4", "--dds", "fast", "--domain", domain,
                  "--run-id", run_id_, "--crash-at-step", "250", "--step-timeout-s", "8"},
                 dir_ / "agent4.log");
  const RunOutcome r =
      run_farmsim(scenario, dir_ / "out",
                  {"--external", "agent:4", "--domain", domain, "--step-timeout-s", "8"}, run_id_);
  EXPECT_EQ(agent.wait(), 128 + SIGKILL);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("turbine 4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("step 250"), std::string::npos) << r.output;
  EXPECT_FALSE(r.manifest["complete"].get<bool>());
  bool external = false;
  for (const auto& p : r.manifest["processes"]) external = external || p.value("external", false);
  EXPECT_TRUE(external) << r.manifest["processes"].dump();
}

TEST_F(Cosim, InterruptStopsEveryProcessAndKeepsWhatWasRecorded) {
  const fs::path scenario = farm::test::config("scenarios/farm_row5_derate_upstream.yaml");
  ChildRun run({farmsim(), "run", scenario.string(), "--out", (dir_ / "out").string(), "--no-plots",
                "--quiet", "--run-id", run_id_},
               dir_ / "out.txt");
  // Wait until the run is under way (the Start is logged), then Ctrl-C.
  for (int i = 0; i < 1200 && run.output().find("started") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  run.signal(SIGINT);
  EXPECT_EQ(run.wait(), 130) << run.output();
  const auto manifest = farm::test::read_json(dir_ / "out" / "manifest.json");
  EXPECT_FALSE(manifest["complete"].get<bool>());
  for (const auto& p : manifest["processes"]) {
    if (p["role"] != "recorder") {
      EXPECT_FALSE(p["exit"].get<std::string>().empty()) << p.dump();
    }
  }
}

// ---- bad samples ------------------------------------------------------------------------------

TEST_F(Cosim, BadSamplesAreRejectedCountedAndChangeNothing) {
  const fs::path scenario = short_row(dir_, 300, 150);
  const RunOutcome clean =
      run_farmsim(scenario, dir_ / "clean", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;

  const auto lease = farm::transport::DomainLease::acquire(
      farm::transport::kTestDomainFirst, farm::transport::kTestDomainLast, ::getpid() + 7);
  ChildRun run(
      {farmsim(), "run", scenario.string(), "--out", (dir_ / "dirty").string(), "--no-plots",
       "--quiet", "--run-id", run_id_, "--domain", std::to_string(lease.id()), "--dds", "mixed"},
      dir_ / "dirty.txt");
  // An intruder on the run's domain: it waits until the run is past step 100 (every
  // participant has then completed step 99), then publishes one sample of each bad kind.
  farm::transport::BusOptions o;
  o.vendor = farm::transport::Vendor::kCyclone;
  o.domain_id = lease.id();
  o.participant_name = "intruder";
  auto bus = farm::transport::make_bus(o);
  bus->subscribe(farm::transport::Topic::kTurbineStatus);
  bus->advertise(farm::transport::Topic::kTurbineCommand);
  bus->advertise(farm::transport::Topic::kFarmReference);
  bus->advertise(farm::transport::Topic::kPlantRecord);
  bus->advertise(farm::transport::Topic::kStatusRecord);
  long seen = -1;
  // Generous, for a loaded machine; a run that ends (fails) before step 100 ends the wait.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  while (seen < 100 && run.running() && std::chrono::steady_clock::now() < deadline) {
    bus->wait(std::chrono::milliseconds(200));
    for (const auto& s : bus->take<farm::transport::TurbineStatus>())
      seen = std::max<long>(seen, s.step);
  }
  ASSERT_GE(seen, 100) << run.output();
  // Wait until every reader of the run has matched the intruder's writers (the plant reads
  // commands, the five agents references, the recorder the plant's and the farm controller's
  // records).
  while ((bus->matched_readers(farm::transport::Topic::kTurbineCommand) < 1 ||
          bus->matched_readers(farm::transport::Topic::kFarmReference) < 5 ||
          bus->matched_readers(farm::transport::Topic::kPlantRecord) < 1 ||
          bus->matched_readers(farm::transport::Topic::kStatusRecord) < 1) &&
         run.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::int64_t future = 5000;
  bus->publish(farm::transport::TurbineCommand{2, future, nan, 1e6});         // non-finite
  bus->publish(farm::transport::TurbineCommand{2, future, 0.1, inf});         // non-finite
  bus->publish(farm::transport::TurbineCommand{99, future, 0.1, 1e6});        // unknown turbine
  bus->publish(farm::transport::TurbineCommand{2, 1, 0.1, 1e6});              // past step
  bus->publish(farm::transport::FarmReference{3, 0, future, nan, 450e3});     // non-finite
  bus->publish(farm::transport::FarmReference{3, 0, future, inf, 450e3});     // non-finite
  bus->publish(farm::transport::FarmReference{3, 0, future, 3e6, -1.0});      // negative limit
  bus->publish(farm::transport::FarmReference{3, 0, future, 3e6, 450e3, 0});  // holds no step
  bus->publish(farm::transport::FarmReference{77, 0, future, 3e6, 450e3});    // unknown turbine
  bus->publish(farm::transport::FarmReference{3, 0, 1, 3e6, 450e3});          // past step
  // Well formed, but inside the hold of the reference that will be in force: turbine 3's
  // relayed references hold 256 steps (1 + 256 m on), so the one from step 4865 holds to 5120.
  bus->publish(farm::transport::FarmReference{3, 0, future, 3e6, 450e3});
  // Plant records of the farm's one block (turbines 1..5), well formed but for one defect each.
  auto record = [](std::uint16_t block, std::int64_t step) {
    farm::transport::PlantRecord rec;
    rec.block = block;
    rec.step = step;
    rec.count = 5;
    for (std::uint16_t j = 0; j < 5; ++j) {
      rec.measurements[j] = {static_cast<std::uint16_t>(j + 1), step, 1.0, 50.0, 1e7, 0.0, 5e6};
      rec.commands[j] = {static_cast<std::uint16_t>(j + 1), step, 0.0, 1e7};
      rec.truths[j].turbine_id = static_cast<std::uint16_t>(j + 1);
      rec.truths[j].step = step;
    }
    return rec;
  };
  auto nan_record = record(0, future);
  nan_record.measurements[2].rotor_speed_rad_s = nan;
  bus->publish(nan_record);         // non-finite
  bus->publish(record(7, future));  // unknown block (turbines the farm does not have)
  bus->publish(record(0, 1));       // past step
  // Status records likewise (the farm controller's, for the recorder).
  auto status_record = [inf](std::uint16_t block, std::int64_t step) {
    farm::transport::StatusRecord rec;
    rec.block = block;
    rec.step = step;
    rec.count = 5;
    for (std::uint16_t j = 0; j < 5; ++j) {
      rec.statuses[j].turbine_id = static_cast<std::uint16_t>(j + 1);
      rec.statuses[j].step = step;
      rec.statuses[j].thrust_limit_n = inf;
    }
    return rec;
  };
  auto nan_status = status_record(0, future);
  nan_status.statuses[4].power_w = nan;
  bus->publish(nan_status);                // non-finite
  bus->publish(status_record(1, future));  // unknown block
  bus->publish(status_record(0, 2));       // past step
  const int code = run.wait();
  ASSERT_EQ(code, 0) << run.output();
  const auto manifest = farm::test::read_json(dir_ / "dirty" / "manifest.json");
  const auto summary = farm::test::read_json(dir_ / "dirty" / "summary.json");
  // Nothing a bad sample carried reached a computation.
  EXPECT_EQ(manifest["output_hash"], clean.manifest["output_hash"]);
  const auto& r = summary["rejected_samples"];
  // The intruder holds no role of the run, so each of its samples is rejected as a foreign
  // writer's before its values are looked at (docs/protocol.md, "Who may write what"): plant 4,
  // agent 3: 7, agents 1, 2, 4, 5: 1 each (turbine 77's reference), recorder 6 (each record
  // rejected whole, once).
  EXPECT_EQ(r["foreign_writer"], 21) << r.dump(1);
  EXPECT_EQ(r["total"], 21) << r.dump(1);
  bool recorder_counted = false;
  for (const auto& p : r["by_participant"]) {
    if (p["role"] == "plant") {
      EXPECT_EQ(p["total"], 4);
    } else if (p["role"] == "agent") {
      EXPECT_EQ(p["total"], p["turbine"] == 3 ? 7 : 1) << p.dump();
    } else if (p["role"] == "recorder") {
      EXPECT_EQ(p["total"], 6) << p.dump();
      recorder_counted = true;
    }
  }
  EXPECT_TRUE(recorder_counted) << r.dump(1);
}

// ---- isolation --------------------------------------------------------------------------------

TEST_F(Cosim, TwoRunsAtOnceDoNotInterfere) {
  const fs::path scenario = short_row(dir_, 120, 60);
  const RunOutcome inproc =
      run_farmsim(scenario, dir_ / "inproc", {"--transport", "inproc"}, run_id_);
  ASSERT_EQ(inproc.exit_code, 0) << inproc.output;
  ChildRun a({farmsim(), "run", scenario.string(), "--out", (dir_ / "a").string(), "--no-plots",
              "--quiet", "--run-id", run_id_ + "a", "--dds", "cyclone"},
             dir_ / "a.txt");
  ChildRun b({farmsim(), "run", scenario.string(), "--out", (dir_ / "b").string(), "--no-plots",
              "--quiet", "--run-id", run_id_ + "b", "--dds", "fast"},
             dir_ / "b.txt");
  ASSERT_EQ(a.wait(), 0) << a.output();
  ASSERT_EQ(b.wait(), 0) << b.output();
  const auto ma = farm::test::read_json(dir_ / "a" / "manifest.json");
  const auto mb = farm::test::read_json(dir_ / "b" / "manifest.json");
  EXPECT_NE(ma["run"]["domain_id"], mb["run"]["domain_id"]);
  EXPECT_EQ(ma["output_hash"], inproc.manifest["output_hash"]);
  EXPECT_EQ(mb["output_hash"], inproc.manifest["output_hash"]);
  EXPECT_EQ(farm::test::read_json(dir_ / "a" / "summary.json")["rejected_samples"]["total"], 0);
  EXPECT_EQ(farm::test::read_json(dir_ / "b" / "summary.json")["rejected_samples"]["total"], 0);
}
