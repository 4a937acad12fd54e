// Real-time mode's fault model, on configs/scenarios/farm_row3_faults.yaml (60 s, three
// DTU 10 MW in a row, turbine 1 limited to 450 kN, demand 70 % of available): the participant
// under test is started by the test (farmsim run --external ...), killed with SIGKILL and
// started again, while farmsim runs the others in real time. Every run leases its own DDS domain;
// every child is killed and reaped whatever the outcome. The assertions are on the recorded
// physics and the logs, never on how long something took; the figures (detection and hand-back
// times, farm power error) are printed for bench/README.md.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>

#include "process_harness.h"
#include "transport/domain_lease.h"

namespace fs = std::filesystem;
using farm::test::ChildRun;
using Clock = std::chrono::system_clock;

namespace {

constexpr double kThrustLimitN = 450e3;
constexpr double kDt = 0.05;

std::string bin(const std::string& name) {
  return (fs::path(FARMSIM_EXE).parent_path() / name).string();
}

// A results CSV (farm.csv, turbine_NN.csv): columns by name.
struct Series {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    std::vector<double> out;
    if (it == names.end()) return out;
    const auto c = static_cast<std::size_t>(it - names.begin());
    for (const auto& r : rows) out.push_back(r[c]);
    return out;
  }
};

Series read_series(const fs::path& file) {
  Series s;
  std::istringstream in(farm::test::read_file(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (s.names.empty()) {
      s.names = cells;
      continue;
    }
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(std::stod(c));
    s.rows.push_back(row);
  }
  return s;
}

// The real-time run of farm_row3_faults with one participant started by the test.
class RealTimeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = info->name();
    dir_ = farm::test::temp_dir("faults_" + name_);
    run_id_ = "f" + std::to_string(::getpid()) + "-" + name_.substr(0, 24);
    lease_.emplace(farm::transport::DomainLease::acquire(
        farm::transport::kTestDomainFirst, farm::transport::kTestDomainLast, ::getpid() + 11));
    scenario_ = farm::test::config("scenarios/farm_row3_faults.yaml");
  }
  void TearDown() override {
    EXPECT_TRUE(farm::test::processes_with(run_id_).empty()) << "orphans of run " << run_id_;
    // FARM_KEEP_TEST_DIRS=1 keeps the results of passing tests too (to look at the physics).
    if (!HasFailure() && !std::getenv("FARM_KEEP_TEST_DIRS")) fs::remove_all(dir_);
  }

  std::vector<std::string> common() const {
    return {"--scenario", scenario_.string(), "--dds", "cyclone",    "--domain",
            domain(),     "--run-id",         run_id_, "--real-time"};
  }
  std::string domain() const { return std::to_string(lease_->id()); }

  std::unique_ptr<ChildRun> start_farmsim(const std::string& external,
                                          std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {
        FARMSIM_EXE, "run",   scenario_.string(), "--out",  out().string(), "--no-plots", "--quiet",
        "--run-id",  run_id_, "--domain",         domain(), "--real-time",  "--external", external};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildRun>(argv, dir_ / "farmsim.txt");
  }
  std::unique_ptr<ChildRun> start_service(const std::string& exe, std::vector<std::string> extra,
                                          const std::string& log) {
    std::vector<std::string> argv = {bin(exe)};
    const auto c = common();
    argv.insert(argv.end(), c.begin(), c.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildRun>(argv, dir_ / log);
  }
  fs::path out() const { return dir_ / "out"; }

  // Waits until farmsim has published the Start ("started" in its log).
  void wait_started(ChildRun& farmsim) {
    for (int i = 0; i < 1200 && farmsim.output().find("started") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_NE(farmsim.output().find("started"), std::string::npos) << farmsim.output();
  }
  // Sleeps until simulated time t of the run whose Start farmsim just published (step 0 begins
  // start_lead_s = 2 s after it; the exact sim time of each event is computed afterwards from
  // the manifest's start_wall_ns).
  static void sleep_until_sim(Clock::time_point started, double t_s) {
    std::this_thread::sleep_until(started +
                                  std::chrono::milliseconds(static_cast<long>((2.0 + t_s) * 1000)));
  }
  double sim_time_of(Clock::time_point when) const {
    const auto manifest = farm::test::read_json(out() / "manifest.json");
    const auto t0 = manifest["run"]["start_wall_ns"].get<std::int64_t>();
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(when.time_since_epoch());
    return static_cast<double>(ns.count() - t0) * 1e-9;
  }
  nlohmann::json summary() const { return farm::test::read_json(out() / "summary.json"); }

  // The largest |farm power - demand| / demand over [from_s, to_s].
  double farm_error(double from_s, double to_s) const {
    const auto farm = read_series(out() / "farm.csv");
    const auto t = farm.column("Time_s");
    const auto p = farm.column("FarmPwr_kW");
    const auto d = farm.column("FarmDemand_kW");
    double worst = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= from_s && t[i] <= to_s) worst = std::max(worst, std::abs(p[i] - d[i]) / d[i]);
    return worst;
  }

  // The kill-and-restart sequence every restart test runs: waits for the Start, kills `victim`
  // with SIGKILL at simulated kill_at_s, starts the process again with `restart` at
  // restart_at_s, and waits for the run and the restarted process to end (both exit 0). Fills
  // the simulated times of the kill and the restart, and the restarted process.
  struct Restart {
    double kill_s = 0, restart_s = 0;
    std::unique_ptr<ChildRun> again;
  };
  void kill_and_restart(ChildRun& farmsim, ChildRun& victim, double kill_at_s, double restart_at_s,
                        const std::function<std::unique_ptr<ChildRun>()>& restart, Restart& r) {
    wait_started(farmsim);
    ASSERT_FALSE(HasFatalFailure());
    const auto started = Clock::now();
    sleep_until_sim(started, kill_at_s);
    victim.signal(SIGKILL);
    const auto killed_at = Clock::now();
    EXPECT_EQ(victim.wait(std::chrono::seconds(30)), 128 + SIGKILL);
    sleep_until_sim(started, restart_at_s);
    const auto restarted_at = Clock::now();
    r.again = restart();
    ASSERT_EQ(farmsim.wait(std::chrono::seconds(300)), 0) << farmsim.output();
    EXPECT_EQ(r.again->wait(std::chrono::seconds(60)), 0) << r.again->output();
    r.kill_s = sim_time_of(killed_at);
    r.restart_s = sim_time_of(restarted_at);
  }
  // The one spell of local (safe-mode) control of `turbine` in summary.json's real_time block
  // (from_s, to_s); a second spell fails the test.
  static std::optional<std::pair<double, double>> local_spell(const nlohmann::json& rt,
                                                              int turbine) {
    std::optional<std::pair<double, double>> spell;
    for (const auto& s : rt["local_control"]) {
      if (s["turbine"] != turbine) continue;
      EXPECT_FALSE(spell) << rt.dump();
      spell = {s["from_s"].get<double>(), s["to_s"].get<double>()};
    }
    return spell;
  }

  std::string name_, run_id_;
  fs::path dir_, scenario_;
  std::optional<farm::transport::DomainLease> lease_;
};

// Kill -9 turbine 1's agent at t1 = 20 s and start it again at t2 = 35 s: the plant holds its
// last command for the hold time (1 s), then runs the turbine's local controller in safe mode
// (min(last demand, 50 % rated), the thrust limit kept); the farm controller sees the turbine
// lost and expects its safe power of it; the restarted agent takes the turbine back from the
// plant's trim.
TEST_F(RealTimeFaults, AgentKilledAndRestartedTheTurbineStaysUnderItsLimitAndIsTakenBack) {
  auto farmsim = start_farmsim("agent:1");
  auto agent = start_service("turbine_agent", {"--turbine-id", "1"}, "agent1_first.log");
  Restart r;
  kill_and_restart(
      *farmsim, *agent, 20.0, 35.0,
      [&] {
        return start_service("turbine_agent", {"--turbine-id", "1"}, "agent1_again.log");
      },
      r);
  ASSERT_FALSE(HasFatalFailure());
  const double t_kill = r.kill_s, t_restart = r.restart_s;
  const auto& again = r.again;
  const auto rt = summary()["real_time"];
  // One local spell of turbine 1, after the kill, ended after the restart.
  const auto spell = local_spell(rt, 1);
  ASSERT_TRUE(spell) << rt.dump();
  EXPECT_GT(spell->first, t_kill);
  EXPECT_GT(spell->second, t_restart);
  EXPECT_LT(spell->second, 59.0) << "the restarted agent never took the turbine back";
  EXPECT_GE(rt["safe_mode_entries"].get<int>(), 1);
  EXPECT_GE(rt["retakes"].get<int>(), 1);
  EXPECT_NE(again->output().find("taking the turbine back"), std::string::npos) << again->output();

  // While its agent is away (from the kill to the hand-back) the true thrust stays within 3 % of
  // the limit, and the farm within 5 % of the demand from the end of the start-up. (After the
  // hand-back the farm controller's dispatch and the turbine's own thrust loop are in charge
  // again: printed, not asserted here.)
  const auto t1 = read_series(out() / "turbine_01.csv");
  const auto time = t1.column("Time_s");
  const auto thrust = t1.column("RotThrust_kN");
  double max_thrust_n = 0, after_n = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] >= t_kill && time[i] <= spell->second)
      max_thrust_n = std::max(max_thrust_n, thrust[i] * 1e3);
    if (time[i] > spell->second) after_n = std::max(after_n, thrust[i] * 1e3);
  }
  EXPECT_LE(max_thrust_n, 1.03 * kThrustLimitN);
  const double error = farm_error(10.0, 60.0);
  EXPECT_LE(error, 0.05);
  // After the hand-back turbine 1's commands are its agent's again: a late one now and then (it
  // is real time on a shared machine), never as long as the hold time.
  for (const auto& g : rt["gaps"])
    if (g["turbine"] == 1 && g["topic"] == "TurbineCommand" &&
        g["from_s"].get<double>() > spell->second) {
      EXPECT_LT(g["steps"].get<int>(), 20) << g.dump();
    }

  std::printf(
      "[figures] agent lost at %.2f s, local safe mode from %.2f s (detected after %.2f s), "
      "restarted at %.2f s, taken back at %.2f s (%.2f s after the restart); T1 max thrust "
      "%.1f kN while away (limit 450), %.1f kN after; farm power error max %.2f %% of demand "
      "from 10 s\n",
      t_kill, spell->first, spell->first - t_kill, t_restart, spell->second,
      spell->second - t_restart, max_thrust_n / 1e3, after_n / 1e3, 100 * error);
}

// Under DDS Security (every process --secure, the files of `farmsim security init`): kill -9
// turbine 1's agent at 20 s and start it again at 35 s with the same identity (its certificate,
// key and permissions): the restarted participant authenticates again, its statuses are
// recorded again, and it takes the turbine back from the plant's safe mode.
TEST_F(RealTimeFaults, SecuredAgentRestartedWithItsIdentityRejoinsAndTakesTheTurbineBack) {
  const fs::path sec = dir_ / "security";
  {
    ChildRun init({FARMSIM_EXE, "security", "init", sec.string(), scenario_.string()},
                  dir_ / "security_init.txt");
    ASSERT_EQ(init.wait(std::chrono::seconds(120)), 0) << init.output();
  }
  const std::vector<std::string> secure = {"--secure", "--security", sec.string()};
  auto farmsim = start_farmsim("agent:1", secure);
  std::vector<std::string> agent_args = {"--turbine-id", "1"};
  agent_args.insert(agent_args.end(), secure.begin(), secure.end());
  auto agent = start_service("turbine_agent", agent_args, "agent1_first.log");
  Restart r;
  kill_and_restart(
      *farmsim, *agent, 20.0, 35.0,
      [&] { return start_service("turbine_agent", agent_args, "agent1_again.log"); }, r);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_NE(r.again->output().find("taking the turbine back"), std::string::npos)
      << r.again->output();

  const double t_kill = r.kill_s, t_restart = r.restart_s;
  const auto rt = summary()["real_time"];
  // One local spell of turbine 1: after the kill, ended (taken back) after the restart.
  const auto spell = local_spell(rt, 1);
  ASSERT_TRUE(spell) << rt.dump();
  EXPECT_GT(spell->first, t_kill);
  EXPECT_GT(spell->second, t_restart);
  EXPECT_LT(spell->second, 59.0) << "the restarted agent never took the turbine back";
  EXPECT_GE(rt["retakes"].get<int>(), 1);
  // Turbine 1's statuses: missing from the kill until the restarted agent's first (the longest
  // gap after the kill), recorded again after it.
  std::optional<std::pair<double, double>> absence;
  for (const auto& g : rt["gaps"]) {
    if (g["turbine"] != 1 || g["topic"] != "TurbineStatus") continue;
    const double from = g["from_s"].get<double>(), to = g["to_s"].get<double>();
    if (from >= t_kill - 1.0 && (!absence || to - from > absence->second - absence->first))
      absence = {from, to};
  }
  ASSERT_TRUE(absence) << "no TurbineStatus gap of turbine 1 after its kill: " << rt.dump();
  EXPECT_GT(absence->second, t_restart) << rt.dump();
  EXPECT_LT(absence->second, 59.0) << "turbine 1's statuses were not recorded again: " << rt.dump();
  const auto t1 = read_series(out() / "turbine_01.csv");
  EXPECT_EQ(t1.rows.size(), 601u);
  const double error = farm_error(10.0, 60.0);
  EXPECT_LE(error, 0.05);
  std::printf(
      "[figures] secured: agent lost at %.2f s, statuses missing %.2f s .. %.2f s, restarted "
      "at %.2f s, taken back at %.2f s; farm power error max %.2f %% of demand from 10 s\n",
      t_kill, absence->first, absence->second, t_restart, spell->second, 100 * error);
}

// Kill -9 the farm controller at 20 s and start it again at 30 s: the agents keep their last
// references, the farm keeps its demand, and the restarted farm controller resumes its dispatch
// from the agents' statuses (FarmStatus again to the end).
TEST_F(RealTimeFaults, FarmControllerKilledAndRestartedTheFarmKeepsItsDemand) {
  auto farmsim = start_farmsim("farm_controller");
  auto fc = start_service("farm_controller", {}, "fc_first.log");
  Restart r;
  kill_and_restart(
      *farmsim, *fc, 20.0, 30.0,
      [&] { return start_service("farm_controller", {}, "fc_again.log"); }, r);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_NE(r.again->output().find("resuming"), std::string::npos) << r.again->output();

  const double t_kill = r.kill_s, t_restart = r.restart_s;
  const auto rt = summary()["real_time"];
  // The FarmStatus gap covers the absence and nothing after the restart's first dispatch.
  bool gap = false;
  for (const auto& g : rt["gaps"]) {
    if (g["topic"] != "FarmStatus") continue;
    gap = true;
    EXPECT_GE(g["from_s"].get<double>(), t_kill - 1.0) << g.dump();
    EXPECT_LE(g["to_s"].get<double>(), t_restart + 5.0) << g.dump();
  }
  EXPECT_TRUE(gap) << rt.dump();
  EXPECT_EQ(rt["safe_mode_entries"].get<int>(), 0) << rt.dump();
  const double error = farm_error(10.0, 60.0);
  EXPECT_LE(error, 0.05);
  std::printf(
      "[figures] farm controller lost %.2f s .. %.2f s; farm power error max %.2f %% of demand "
      "from 10 s\n",
      t_kill, t_restart, 100 * error);
}

// Kill -9 the plant at 10 s: every agent and the farm controller notices by itself within its
// timeout (5 s here) and leaves with "plant lost"; farmsim fails the run naming the plant.
TEST_F(RealTimeFaults, PlantKilledEveryoneLeavesWithAClearMessage) {
  auto farmsim = start_farmsim("plant", {"--step-timeout-s", "5"});
  auto plant = start_service("farm_plant", {"--step-timeout-s", "5"}, "plant.log");
  wait_started(*farmsim);
  sleep_until_sim(Clock::now(), 10.0);
  plant->signal(SIGKILL);
  EXPECT_EQ(plant->wait(std::chrono::seconds(30)), 128 + SIGKILL);
  EXPECT_EQ(farmsim->wait(std::chrono::seconds(120)), 1) << farmsim->output();
  EXPECT_NE(farmsim->output().find("plant lost"), std::string::npos) << farmsim->output();
  const auto manifest = farm::test::read_json(out() / "manifest.json");
  EXPECT_FALSE(manifest["complete"].get<bool>());
  int agents = 0;
  for (const auto& p : manifest["processes"]) {
    if (p.value("external", false)) continue;
    if (p["role"] == "recorder") continue;
    EXPECT_FALSE(p["exit"].get<std::string>().empty()) << p.dump();
    const std::string log = farm::test::read_file(
        out() / "logs" /
        (p["role"] == "agent" ? "agent_" + std::to_string(p["turbine"].get<int>()) + ".log"
                              : std::string("farm_controller.log")));
    EXPECT_NE(log.find("plant lost"), std::string::npos) << p.dump() << "\n" << log;
    agents += p["role"] == "agent";
  }
  EXPECT_EQ(agents, 3);
}

}  // namespace
