// cosim_scaling: the lock-step co-simulation's speed for 1..100 turbines, in one run, side by side
// (bench/README.md "Lock-step co-simulation over DDS"):
//   inproc     the farm in one thread (farmsim run --transport inproc): the simulation's own cost;
//   lockstep   the lock-step services in threads of this process over the in-process bus: the
//              protocol without DDS;
//   cyclone, fast, mixed   the services as processes over DDS (farmsim run --transport dds),
//              recorded and conducted in this process, like farmsim does.
// For each: real-time factor (simulated time over the plant's stepping time, and over the time
// until the recorder held the last step), per-step latency (median, 99th percentile: the plant's
// step period, from its FARM_LOCKSTEP_TIMES record), resident memory of the service processes
// (VmHWM), CPU per step of each role and context switches per step (/proc, while stepping),
// and whether the run gave the in-process output hash. Per vendor, a bare ping-pong round trip over
// the Bus (two processes, the project's QoS, echoed where a step runs: the receive thread) gives
// the 1-turbine ratio step / RTT; the same with each side on its own thread is shown beside it.
// --json writes every figure to a file, --plot draws them into a PNG
// (scripts/plot_cosim_scaling.py).
//
// The farms are near-square grids of DTU 10 MW at 5 D (generated in a temporary folder), 9 m/s
// from the west. Three kinds of farm control (--references):
//   relay     no farm_controller block: the farm controller relays the scenario's references
//             (sent kRelayLeadSteps ahead); here they are constant, so each FarmReference holds
//             for kRelayMaxHoldSteps (FarmReference::hold_steps);
//   ramp      the same, with every turbine's power reference ramping down over the run (10 to
//             9.5 MW, above what the wind offers: the turbines stay greedy), so that each
//             turbine's reference changes every step: a FarmReference per turbine and step, the
//             heaviest traffic;
//   dispatch  a farm_controller block: demand 90 % of the available power, dispatched every 20
//             steps (1 s), as the project's farm scenarios do: the agents wait for the dispatch
//             step's references.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "farm_controller/service/farm_controller_service.h"
#include "farmsim/lib/cosim/launcher.h"
#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/results.h"
#include "plant/service/plant_service.h"
#include "recorder/service/recorder_service.h"
#include "scenario/farm_references.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/domain_lease.h"
#include "turbine_agent/service/agent_service.h"

namespace fs = std::filesystem;
using namespace farm;
using Clock = std::chrono::steady_clock;

namespace {

// The first ~0.1 s of a lock-step run step 1.3 to 2 times slower than the rest on this machine,
// at 1 and 10 turbines, over both vendors and in process alike: the
// machine settling to the load, not the simulation. A 30 s run of 1 turbine lasts about 80 ms, so
// it measured mostly that start. The runs are therefore long enough for it to weigh a few per cent:
// 1200 simulated seconds divided by the farm size, at least 30 (1 turbine: 24 000 steps, 2-5 s
// of stepping; 100 turbines: 600 steps, 3-10 s). The shipped scenarios simulate 60 to 2400 s.
double default_duration_s(int turbines) {
  return std::max(30.0, 1200.0 / turbines);
}
// The ping-pong's warm-up lasts at least this long (and max(200, round trips / 10) round trips).
constexpr auto kWarmUp = std::chrono::milliseconds(250);

// ---- statistics ---------------------------------------------------------------------------------

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Stats {
  double mean_ms = 0, median_ms = 0, p99_ms = 0, max_ms = 0;
};

Stats stats_ms(const std::vector<double>& seconds) {
  Stats s;
  if (seconds.empty()) return s;
  double sum = 0;
  for (double x : seconds) sum += x;
  s.mean_ms = 1e3 * sum / static_cast<double>(seconds.size());
  s.median_ms = 1e3 * quantile(seconds, 0.5);
  s.p99_ms = 1e3 * quantile(seconds, 0.99);
  s.max_ms = 1e3 * *std::max_element(seconds.begin(), seconds.end());
  return s;
}

// Step k's latency: from the plant completing step k - 1 (every command in) to completing step
// k: the lock-step period, on the critical path (the recorder is not: it may lag and catch up).
struct StepClock {
  std::vector<std::int64_t> done_ns;
  void reserve(long steps) { done_ns.reserve(static_cast<std::size_t>(steps) + 1); }
  void mark() {
    done_ns.push_back(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
            .count());
  }
  std::vector<double> intervals() const {
    std::vector<double> out;
    for (std::size_t i = 1; i < done_ns.size(); ++i)
      out.push_back(1e-9 * static_cast<double>(done_ns[i] - done_ns[i - 1]));
    return out;
  }
  double span_s() const {
    return done_ns.size() < 2 ? 0 : 1e-9 * static_cast<double>(done_ns.back() - done_ns.front());
  }
};

// The plant's step times from its FARM_LOCKSTEP_TIMES file (Participant::record_step_times): its
// waits are the steps 0..n in order.
StepClock plant_clock_from(const fs::path& dir) {
  StepClock c;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind("plant-", 0) != 0) continue;
    std::ifstream in(e.path());
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const auto a = line.find(',');
      const auto b = line.find(',', a + 1);
      if (a == std::string::npos || b == std::string::npos) continue;
      c.done_ns.push_back(std::stoll(line.substr(a + 1, b - a - 1)));
    }
  }
  return c;
}

// ---- memory
// ---------------------------------------------------------------------------------------

long status_kib(pid_t pid, const char* key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::atol(line.c_str() + k.size());
  return 0;
}

struct ChildMemory {
  std::string name;
  long hwm_kib = 0;
  double cpu_s = 0;           // user + system, every thread, since the process started
  long context_switches = 0;  // voluntary + involuntary, every thread: about its wake-ups
};

// CPU time (user + system) of a process from /proc/PID/stat, in seconds.
double cpu_seconds(const std::string& stat_content) {
  const auto close = stat_content.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(stat_content.substr(close + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i)
    if (i >= 14) ticks += std::atof(field.c_str());  // utime (14), stime (15)
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double self_cpu_seconds() {
  std::ifstream stat("/proc/self/stat");
  return cpu_seconds(
      std::string((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>()));
}

// Context switches of every thread of a process (/proc/PID/task/*/status).
long context_switches(const fs::path& proc_dir) {
  long sum = 0;
  std::error_code ec;
  for (const auto& t : fs::directory_iterator(proc_dir / "task", ec)) {
    std::ifstream in(t.path() / "status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 ||
          line.rfind("nonvoluntary_ctxt_switches:", 0) == 0)
        sum += std::atol(line.c_str() + line.find(':') + 1);
  }
  return sum;
}

// UDP datagrams sent in this network namespace so far (/proc/net/snmp, Udp: OutDatagrams):
// every process of a run on loopback; -1 if unreadable.
long udp_datagrams_sent() {
  std::ifstream in("/proc/net/snmp");
  std::string names, values, line;
  while (std::getline(in, line)) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (names.empty()) {
      names = line;
    } else {
      values = line;
      break;
    }
  }
  std::istringstream n(names), v(values);
  std::string name, value;
  while (n >> name && v >> value)
    if (name == "OutDatagrams") return std::atol(value.c_str());
  return -1;
}

// VmHWM of every live child of this process (the services, while they wait for the Stop).
std::vector<ChildMemory> children_memory() {
  std::vector<ChildMemory> out;
  const pid_t self = ::getpid();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string pid_s = e.path().filename().string();
    if (pid_s.empty() || !std::all_of(pid_s.begin(), pid_s.end(), ::isdigit)) continue;
    std::ifstream stat(e.path() / "stat");
    std::string content((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = content.rfind(')');
    const auto open = content.find('(');
    if (close == std::string::npos || open == std::string::npos) continue;
    std::istringstream rest(content.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid != self) continue;
    out.push_back({content.substr(open + 1, close - open - 1),
                   status_kib(static_cast<pid_t>(std::atol(pid_s.c_str())), "VmHWM"),
                   cpu_seconds(content), context_switches(e.path())});
  }
  return out;
}

// ---- scenarios
// --------------------------------------------------------------------------------------

fs::path source_path(const std::string& relative) {
  return fs::path(FARM_SOURCE_DIR) / relative;
}

// A near-square grid (rows <= columns) of n DTU 10 MW at 5 D and its 9 m/s scenario.
fs::path write_scenario(const fs::path& dir, int n, double duration_s, const std::string& kind) {
  int rows = 1;
  for (int r = 1; r * r <= n; ++r)
    if (n % r == 0) rows = r;
  const int columns = n / rows;
  const fs::path farm = dir / ("farm_" + std::to_string(n) + ".yaml");
  std::ofstream f(farm);
  f << "name: bench_grid_" << n << "\n"
    << "description: " << rows << " x " << columns << " DTU 10 MW at 5 D (cosim_scaling)\n"
    << "turbine_library: " << source_path("configs/turbines").string() << "\n"
    << "grid:\n  type: dtu10mw\n  rows: " << rows << "\n  columns: " << columns
    << "\n  spacing_x_d: 5.0\n  spacing_y_d: 5.0\n  origin_x_m: 0.0\n  origin_y_m: 0.0\n"
    << "ambient:\n  wind_speed_m_s: 9.0\n  direction_deg: 270.0\n  turbulence_intensity: 0.06\n"
    << "  shear_exponent: 0.0\n  reference_height_m: -1\n  air_density_kg_m3: 1.225\n"
    << "wake:\n  velocity_model: gauss\n  rotor_points: 3\n";
  f.close();
  const fs::path scenario = dir / ("scenario_" + std::to_string(n) + "_" + kind + ".yaml");
  std::ofstream s(scenario);
  s << "name: bench_cosim_" << n << "\n"
    << "description: cosim_scaling, " << n << " turbines\n"
    << "farm: " << farm.string() << "\n"
    << "controller: " << source_path("configs/controllers/dtu10mw.yaml").string() << "\n"
    << "duration_s: " << duration_s << "\ncontrol_step_s: 0.05\noutput_every: 2\nseed: 1\n"
    << "wake_dynamics:\n  wake_step_s: 1.0\n  ct_filter_time_constant_s: 5.0\n"
    << "  advection_factor: 1.0\n"
    << "wind:\n  speed_m_s: 9.0\n  direction_deg: 270.0\n";
  if (kind == "ramp") {
    s << "references:\n  turbines:\n";
    for (int id = 1; id <= n; ++id)
      s << "    - id: " << id << "\n      power_w: {type: ramps, times_s: [0, " << duration_s
        << "], values: [10.0e6, 9.5e6]}\n";
  }
  if (kind == "dispatch")
    s << "farm_controller:\n  period_steps: 20\n"
      << "  demand: {type: fraction_of_available, base_fraction: 0.90, amplitude_fraction: 0.05}\n"
      << "  dispatch: {split: proportional, redistribution: true}\n";
  return scenario;
}

// ---- one lock-step run
// ---------------------------------------------------------------------------

struct RunRecord {
  std::string mode;
  std::string references;  // relay | ramp | dispatch
  int turbines = 0;
  long steps = 0;
  bool ok = false;
  std::string failure;
  double dt_s = 0;
  double stepping_s = 0;
  double recorder_stepping_s = 0;  // from the Start to the recorder holding the last step
  double join_s = 0;
  Stats step;
  std::uint64_t hash = 0;
  std::optional<bool> same_hash;
  long agent_hwm_kib_max = 0;
  long agent_hwm_kib_median = 0;
  long plant_hwm_kib = 0;
  long controller_hwm_kib = 0;
  // CPU (user + system) per step while stepping, per role, and context switches per step of
  // every process: what a step costs the 2 cores besides its latency.
  double plant_cpu_ms = 0, agents_cpu_ms = 0, controller_cpu_ms = 0, recorder_cpu_ms = 0;
  double switches_per_step = 0;
  double datagrams_per_step = 0;  // UDP, every process of the host's namespace
};

void fill_timing(RunRecord& r, const StepClock& clock) {
  r.stepping_s = clock.span_s();
  r.step = stats_ms(clock.intervals());
}

RunRecord run_inproc(const sim::FarmScenario& s) {
  RunRecord r;
  r.mode = "inproc";
  StepClock clock;
  clock.reserve(s.steps);
  const auto result =
      sim::run_farm_scenario(s, sim::SeriesOutput::in_memory(), [&](long, long) { clock.mark(); });
  fill_timing(r, clock);
  r.hash = result.hash();
  r.ok = true;
  return r;
}

// Every participant in a thread of this process, each with its own in-process bus.
RunRecord run_lockstep_threads(const sim::FarmScenario& s) {
  RunRecord r;
  r.mode = "lockstep";
  const auto ids = sim::turbine_ids(s);
  const std::string run_id = "bench-" + std::to_string(::getpid());
  const std::uint64_t hash = sim::scenario_hash(s);
  transport::BusOptions bo;
  bo.vendor = transport::Vendor::kInProcess;
  bo.domain_id = 7;
  sim::ServiceSettings settings;
  struct Member {
    std::unique_ptr<transport::Bus> bus;
    std::unique_ptr<transport::lockstep::Participant> participant;
  };
  auto make = [&](transport::Role role, std::uint16_t id, std::string name) {
    Member m;
    // The services' per-turbine routing (their main.cpp): an agent its own turbine.
    bo.turbines = role == transport::Role::kAgent ? std::vector<std::uint16_t>{id} : ids;
    m.bus = transport::make_bus(bo);
    m.participant = std::make_unique<transport::lockstep::Participant>(
        *m.bus, transport::lockstep::Identity{role, id, run_id, hash, std::move(name)});
    return m;
  };
  Member recorder = make(transport::Role::kRecorder, 0, "recorder");
  std::vector<Member> members;
  members.push_back(make(transport::Role::kPlant, 0, "plant"));
  for (auto id : ids)
    members.push_back(make(transport::Role::kAgent, id, "agent of turbine " + std::to_string(id)));
  members.push_back(make(transport::Role::kFarmController, 0, "farm controller"));
  members.front().participant->record_step_times(true);  // the plant
  std::vector<std::thread> threads;
  for (auto& m : members) {
    threads.emplace_back([&s, &settings, p = m.participant.get()] {
      try {
        const auto role = p->identity().role;
        if (role == transport::Role::kPlant) sim::run_plant_service(*p, s, settings);
        if (role == transport::Role::kAgent) sim::run_agent_service(*p, s, settings);
        if (role == transport::Role::kFarmController)
          sim::run_farm_controller_service(*p, s, settings);
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", p->identity().name, e.what());
      }
    });
  }
  const auto run = sim::run_recorder_service(*recorder.participant, s, settings);
  for (auto& t : threads) t.join();
  StepClock clock;
  for (const auto& t : members.front().participant->step_times())
    clock.done_ns.push_back(t.ready_ns);
  fill_timing(r, clock);
  r.join_s = run.join_wall_s;
  r.recorder_stepping_s = run.stepping_wall_s;
  r.ok = run.complete;
  r.failure = run.failure;
  r.hash = run.result.hash();
  return r;
}

RunRecord run_dds(const sim::FarmScenario& s, const fs::path& file, const std::string& mode,
                  const fs::path& work, const fs::path& service_dir, double start_timeout_s,
                  transport::lockstep::ShutdownSignals& signals) {
  RunRecord r;
  r.mode = mode;
  sim::LaunchOptions o;
  o.settings.start_timeout =
      std::chrono::nanoseconds(static_cast<long long>(start_timeout_s * 1e9));
  const auto plus = mode.find('+');
  o.vendor = mode.substr(0, plus);
  o.log_dir = work / ("logs_" + mode + "_" + std::to_string(s.farm.turbines.size()));
  o.service_dir = service_dir;
  const fs::path times = o.log_dir.string() + ".times";
  fs::remove_all(times);
  fs::create_directories(times);
  ::setenv("FARM_LOCKSTEP_TIMES", times.c_str(), 1);  // the services inherit it
  std::vector<ChildMemory> memory, first;
  long first_k = -1, last_k = -1;
  double self_first = 0, self_last = 0;
  long self_switches_first = 0, self_switches_last = 0;  // the recorder's (this process)
  long datagrams_first = -1, datagrams_last = -1;
  const auto launched = sim::launch_and_record(
      s, file, o,
      [&](long k, long n) {
        if (first_k < 0) {
          first = children_memory();
          self_first = self_cpu_seconds();
          self_switches_first = context_switches("/proc/self");
          datagrams_first = udp_datagrams_sent();
          first_k = k;
        }
        if (k == n) {  // they wait for the Stop: still there
          memory = children_memory();
          self_last = self_cpu_seconds();
          self_switches_last = context_switches("/proc/self");
          datagrams_last = udp_datagrams_sent();
          last_k = k;
        }
      },
      &signals);
  ::unsetenv("FARM_LOCKSTEP_TIMES");
  fill_timing(r, plant_clock_from(times));
  r.join_s = launched.run.join_wall_s;
  r.recorder_stepping_s = launched.run.stepping_wall_s;
  r.ok = launched.run.complete;
  r.failure = launched.run.failure;
  r.hash = launched.run.result.hash();
  if (last_k > first_k && first.size() == memory.size()) {
    const double steps = static_cast<double>(last_k - first_k);
    double switches = 0;
    for (std::size_t i = 0; i < memory.size(); ++i) {
      const double ms = 1e3 * (memory[i].cpu_s - first[i].cpu_s) / steps;
      switches += static_cast<double>(memory[i].context_switches - first[i].context_switches);
      if (memory[i].name == "turbine_agent") r.agents_cpu_ms += ms;
      if (memory[i].name == "farm_plant") r.plant_cpu_ms = ms;
      if (memory[i].name == "farm_controller") r.controller_cpu_ms = ms;
    }
    r.recorder_cpu_ms = 1e3 * (self_last - self_first) / steps;
    switches += static_cast<double>(self_switches_last - self_switches_first);
    r.switches_per_step = switches / steps;
    if (datagrams_first >= 0 && datagrams_last >= datagrams_first)
      r.datagrams_per_step = static_cast<double>(datagrams_last - datagrams_first) / steps;
  }
  std::vector<long> agents;
  for (const auto& m : memory) {
    if (m.name == "turbine_agent") agents.push_back(m.hwm_kib);
    if (m.name == "farm_plant") r.plant_hwm_kib = m.hwm_kib;
    if (m.name == "farm_controller") r.controller_hwm_kib = m.hwm_kib;
  }
  if (!agents.empty()) {
    std::sort(agents.begin(), agents.end());
    r.agent_hwm_kib_max = agents.back();
    r.agent_hwm_kib_median = agents[agents.size() / 2];
  }
  return r;
}

// ---- ping-pong over the Bus
// ----------------------------------------------------------------------
// Two ways to echo, both over the Bus with the project's QoS, in two processes:
//   receive  the floor of one exchange, as a lock-step step makes it: the ping publishes a
//            TurbineMeasurement, the pong answers with a TurbineCommand from its receive thread
//            (Bus::act_when_ready, as the agent does), and the ping sends the next one from its
//            own receive thread. Nobody reads its own samples.
//   app      one topic (TurbineCommand) both ways, each side waiting on its own thread
//            (Bus::wait): two thread switches more per round trip, and each side also gets its
//            own samples: the floor of a thread-switching design.

enum class Echo { kReceiveThread, kAppThread };

const char* echo_name(Echo e) {
  return e == Echo::kReceiveThread ? "receive" : "app";
}

// The echo side (a child process). A negative step ends it; so do 60 s of silence and the
// parent's death.
int pong_app_thread(transport::Bus& bus) {
  bus.subscribe(transport::Topic::kTurbineCommand);
  bus.advertise(transport::Topic::kTurbineCommand);
  std::vector<transport::TurbineCommand> in;
  auto last = Clock::now();
  for (;;) {
    if (bus.wait(std::chrono::milliseconds(200)) != transport::WaitResult::kData) {
      if (Clock::now() - last > std::chrono::seconds(60)) return 1;
      continue;
    }
    in.clear();
    bus.take_into(in);
    for (auto c : in) {  // every TurbineCommand from turbine 1 goes back as turbine 2
      if (c.turbine_id != 1) continue;
      if (c.step < 0) return 0;
      last = Clock::now();
      c.turbine_id = 2;
      bus.publish(c);
    }
  }
}

int pong_receive_thread(transport::Bus& bus) {
  bus.subscribe(transport::Topic::kTurbineMeasurement);
  bus.advertise(transport::Topic::kTurbineCommand);
  std::vector<transport::TurbineMeasurement> in;
  bool stop = false;
  auto last = Clock::now();
  const std::function<void()> drain = [&] { bus.take_into(in); };
  const std::function<bool()> ready = [&] { return !in.empty(); };
  const std::function<bool()> act = [&] {  // every measurement goes back as a command
    for (const auto& m : in) {
      if (m.step < 0) {
        stop = true;
        break;
      }
      transport::TurbineCommand c;
      c.turbine_id = m.turbine_id;
      c.step = m.step;
      bus.publish(c);
    }
    in.clear();
    last = Clock::now();
    return !stop;
  };
  // As Participant::run_steps: the caller drains first (act_when_ready returns at once while a
  // sample is queued) and acts on what is there; the receive path acts while it waits.
  for (;;) {
    drain();
    if (ready() && !act()) return 0;
    const auto r = bus.act_when_ready(std::chrono::milliseconds(200), drain, ready, act);
    if (stop) return 0;
    if (r == transport::WaitResult::kInterrupted) return 1;
    if (r == transport::WaitResult::kTimeout && Clock::now() - last > std::chrono::seconds(60))
      return 1;
  }
}

int pong_main(const std::string& vendor, int domain, const std::string& echo) {
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  transport::BusOptions bo;
  bo.vendor = transport::parse_vendor(vendor);
  bo.domain_id = domain;
  bo.participant_name = "pong";
  auto bus = transport::make_bus(bo);
  return echo == "receive" ? pong_receive_thread(*bus) : pong_app_thread(*bus);
}

struct PingResult {
  std::string vendor;
  Echo echo = Echo::kReceiveThread;
  bool ok = false;
  Stats rtt;
  long round_trips = 0;
};

// How each echo is wired, seen from the ping.
struct PingWiring {
  transport::Topic out, back;  // what the ping sends, what comes back
  std::uint16_t back_id;       // the turbine of an echo
  std::size_t own;             // the ping's own endpoints among those it matches
};

PingWiring ping_wiring(Echo echo) {
  if (echo == Echo::kReceiveThread)
    return {transport::Topic::kTurbineMeasurement, transport::Topic::kTurbineCommand, 1, 0};
  // One topic both ways: the echo comes back as turbine 2, and each side reads its own samples.
  return {transport::Topic::kTurbineCommand, transport::Topic::kTurbineCommand, 2, 1};
}

PingResult ping(const std::string& vendor, Echo echo, long round_trips,
                const std::string& self_exe) {
  PingResult out;
  out.vendor = vendor;
  out.echo = echo;
  auto lease = transport::DomainLease::acquire(transport::kRunDomainFirst,
                                               transport::kRunDomainLast, ::getpid() + 17);
  transport::BusOptions bo;
  bo.vendor = transport::parse_vendor(vendor);
  bo.domain_id = lease.id();
  bo.participant_name = "ping";
  auto bus = transport::make_bus(bo);
  const auto wiring = ping_wiring(echo);
  bus->subscribe(wiring.back);
  bus->advertise(wiring.out);
  const std::string domain_s = std::to_string(lease.id());
  const pid_t child = ::fork();
  if (child == 0) {
    ::execl(self_exe.c_str(), self_exe.c_str(), "--pong", vendor.c_str(), "--domain",
            domain_s.c_str(), "--echo", echo_name(echo), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::int64_t step = 1;
  auto send = [&] {
    if (wiring.out == transport::Topic::kTurbineCommand) {
      transport::TurbineCommand c;
      c.turbine_id = 1;
      c.step = step;
      bus->publish(c);
    } else {
      transport::TurbineMeasurement m;
      m.turbine_id = 1;
      m.step = step;
      bus->publish(m);
    }
  };
  std::vector<transport::TurbineCommand> in;
  auto echoed = [&] {
    for (const auto& c : in)
      if (c.turbine_id == wiring.back_id && c.step == step) return true;
    return false;
  };
  // Matching, then probes until one comes back: a volatile sample sent before the other side
  // matched is not delivered.
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while ((bus->matched_readers(wiring.out) < 1 + wiring.own ||
          bus->matched_writers(wiring.back) < 1 + wiring.own) &&
         Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  bool alive = false;
  while (!alive && Clock::now() < deadline) {
    ++step;
    send();
    const auto until = Clock::now() + std::chrono::milliseconds(50);
    while (!alive && Clock::now() < until) {
      bus->wait(std::chrono::milliseconds(10));
      in.clear();
      bus->take_into(in);
      alive = echoed();
    }
  }
  // Warm-up: at least max(200, round_trips / 10) round trips and kWarmUp, then round_trips
  // timed ones.
  const long warmup = std::max<long>(200, round_trips / 10);
  long warmed = 0;
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(round_trips));
  Clock::time_point t0;
  std::optional<Clock::time_point> first;
  auto record = [&] {
    const auto now = Clock::now();
    if (!first) first = t0;
    if (warmed < warmup || now - *first < kWarmUp) {
      ++warmed;
      return;
    }
    rtt.push_back(std::chrono::duration<double>(now - t0).count());
  };
  auto finished = [&] { return static_cast<long>(rtt.size()) >= round_trips; };
  if (alive && echo == Echo::kAppThread) {
    while (!finished()) {
      ++step;
      t0 = Clock::now();
      send();
      bool back = false;
      while (!back) {
        if (bus->wait(std::chrono::seconds(5)) != transport::WaitResult::kData) break;
        in.clear();
        bus->take_into(in);
        back = echoed();
      }
      if (!back) break;
      record();
    }
  } else if (alive) {
    // Each echo is timed and the next ping sent where the echo arrives: the receive thread.
    in.clear();
    const std::function<void()> drain = [&] { bus->take_into(in); };
    const std::function<bool()> ready = echoed;
    const std::function<bool()> act = [&] {
      record();
      in.clear();
      if (finished()) return false;
      ++step;
      t0 = Clock::now();
      send();
      return true;
    };
    ++step;
    t0 = Clock::now();
    send();
    // The caller drains first (act_when_ready returns at once while a sample is queued: an
    // echo that came back before it was called) and acts on what is there.
    while (!finished()) {
      drain();
      while (!finished() && ready()) {
        act();
        drain();
      }
      if (finished()) break;
      if (bus->act_when_ready(std::chrono::seconds(5), drain, ready, act) !=
          transport::WaitResult::kData)
        break;
    }
  }
  alive = alive && finished();
  step = -1;
  send();
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(child, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (::waitpid(child, &status, WNOHANG) == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  out.ok = alive;
  out.round_trips = static_cast<long>(rtt.size());
  out.rtt = stats_ms(rtt);
  return out;
}

// ---- report
// -----------------------------------------------------------------------------------------

std::string num(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A real-time factor: one decimal below 10, where the 5x target is decided.
std::string rtf_text(double rtf) {
  return num(rtf < 10 ? "%.1f" : "%.0f", rtf);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  // Pong mode first: a child of the ping, nothing else in it.
  if (argc == 7 && std::string(argv[1]) == "--pong")
    return pong_main(argv[2], std::atoi(argv[4]), argv[6]);
  transport::lockstep::ShutdownSignals signals;  // before any thread (launcher.h)

  CLI::App app{
      "cosim_scaling: lock-step co-simulation speed for 1..100 turbines, in-process and over each "
      "DDS vendor, with a bare ping-pong round trip per vendor (bench/README.md)"};
  std::string turbines_s = "1,3,10,30,100";
  std::string modes_s = "inproc,lockstep,cyclone,fast";
  double duration_s = 0;  // default_duration_s
  long round_trips = 5000;
  double start_timeout_s = 600;
  std::string work_s, json_s, plot_s;
  std::string service_dir_s = FARM_SERVICE_DIR_DEFAULT;
  if (const char* d = std::getenv("FARM_SERVICE_DIR"); d && *d) service_dir_s = d;
  bool keep = false;
  std::string references_s = "relay";
  app.add_option("--turbines", turbines_s, "farm sizes, comma separated")->capture_default_str();
  app.add_option("--references", references_s,
                 "relay (the scenario's constant references, each held 256 steps), ramp "
                 "(relayed references that change every step: one per turbine and step), "
                 "dispatch (a farm_controller block, every 20 steps); comma separated")
      ->capture_default_str();
  app.add_option("--modes", modes_s, "inproc, lockstep, cyclone, fast, mixed (comma separated)")
      ->capture_default_str();
  app.add_option("--duration-s", duration_s,
                 "simulated seconds per run (0.05 s steps); default: 1200 / turbines, at least 30 "
                 "(runs long enough that their slower first ~0.1 s weighs little)")
      ->check(CLI::PositiveNumber);
  app.add_option("--round-trips", round_trips, "ping-pong round trips per vendor (0: none)")
      ->capture_default_str();
  app.add_option("--start-timeout-s", start_timeout_s,
                 "how long the DDS runs may take to discover each other (103 processes on 2 cores "
                 "take minutes)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--work-dir", work_s,
                 "where the farms, scenarios and logs go (default: a new "
                 "folder in $TMPDIR)");
  app.add_option("--json", json_s, "also write every figure to this JSON file");
  app.add_option("--plot", plot_s,
                 "also draw the speeds and step times into this PNG "
                 "(scripts/plot_cosim_scaling.py, Debian's matplotlib)");
  app.add_option("--service-dir", service_dir_s,
                 "where farm_plant, turbine_agent, "
                 "farm_controller are (env FARM_SERVICE_DIR)")
      ->capture_default_str();
  app.add_flag("--keep", keep, "keep the work folder");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  fs::path work;
  if (work_s.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = (fs::path(tmp && *tmp ? tmp : "/tmp") / "cosim_scaling.XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) {
      std::fprintf(stderr, "cannot make a work folder\n");
      return 1;
    }
    work = tmpl;
  } else {
    work = work_s;
    fs::create_directories(work);
  }
  const std::string self_exe = fs::read_symlink("/proc/self/exe").string();
  auto duration_for = [&](int n) { return duration_s > 0 ? duration_s : default_duration_s(n); };
  const auto modes = split(modes_s);
  std::vector<int> sizes;
  for (const auto& t : split(turbines_s)) sizes.push_back(std::stoi(t));

  std::vector<PingResult> pings;
  if (round_trips > 0) {
    for (const char* v : {"cyclone", "fast"}) {
      bool used = false;
      for (const auto& m : modes) used = used || m.substr(0, m.find('+')) == v || m == "mixed";
      if (!used) continue;
      for (const Echo e : {Echo::kReceiveThread, Echo::kAppThread}) {
        std::fprintf(stderr, "ping-pong over %s, echo on the %s thread ...\n", v, echo_name(e));
        pings.push_back(ping(v, e, round_trips, self_exe));
      }
    }
  }

  std::vector<RunRecord> runs;
  const auto references = split(references_s);
  for (const auto& ref : references)
    if (ref != "relay" && ref != "ramp" && ref != "dispatch") {
      std::fprintf(stderr, "--references: '%s' is not relay, ramp or dispatch\n", ref.c_str());
      return 2;
    }
  for (int n : sizes) {
    if (signals.requested().load()) break;
    for (const auto& ref : references) {
      const fs::path file = write_scenario(work, n, duration_for(n), ref);
      const sim::FarmScenario s = sim::load_farm_scenario(file);
      std::optional<std::uint64_t> reference_hash;
      for (const auto& m : modes) {
        std::fprintf(stderr, "%d turbines, %s, %s ...\n", n, ref.c_str(), m.c_str());
        RunRecord r;
        try {
          if (m == "inproc") {
            r = run_inproc(s);
          } else if (m == "lockstep") {
            r = run_lockstep_threads(s);
          } else if (m == "cyclone" || m == "fast" || m == "mixed") {
            r = run_dds(s, file, m, work, service_dir_s, start_timeout_s, signals);
          } else {
            throw std::invalid_argument("unknown mode " + m);
          }
        } catch (const std::exception& e) {
          r.mode = m;
          r.failure = e.what();
        }
        r.turbines = n;
        r.references = ref;
        r.steps = s.steps;
        r.dt_s = s.control_step_s;
        if (m == "inproc" && r.ok) reference_hash = r.hash;
        if (m != "inproc" && reference_hash && r.ok) r.same_hash = r.hash == *reference_hash;
        if (!r.ok) std::fprintf(stderr, "  failed: %s\n", r.failure.c_str());
        runs.push_back(r);
        if (signals.requested().load()) break;
      }
      if (signals.requested().load()) break;
    }
  }

  // ---- the table ----
  std::string simulated;
  for (int n : sizes)
    simulated +=
        (simulated.empty() ? "" : ", ") + std::to_string(n) + ": " + num("%.0f", duration_for(n));
  std::printf(
      "\nLock-step co-simulation at 0.05 s per step, simulated seconds per farm size (%s); "
      "per-step latency: the plant's step period (all commands of step k in)\n",
      simulated.c_str());
  std::printf(
      "| turbines | references | mode | real-time factor | RTF to the recorder | step mean ms |"
      " step p50 ms | step p99 ms | step max ms | join s | agent VmHWM MiB | plant VmHWM MiB | "
      "same hash |"
      " CPU ms/step plant, agents, ctrl, recorder | ctx sw/step | UDP datagrams/step |\n");
  std::printf("|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|---:|\n");
  for (const auto& r : runs) {
    if (!r.ok) {
      std::printf("| %d | %s | %s | failed: %s ||||||||||||\n", r.turbines, r.references.c_str(),
                  r.mode.c_str(), r.failure.c_str());
      continue;
    }
    const double sim_s = r.dt_s * static_cast<double>(r.steps);
    const std::string rtf = r.stepping_s > 0 ? rtf_text(sim_s / r.stepping_s) : "-";
    const std::string rtf_recorder =
        r.recorder_stepping_s > 0 ? rtf_text(sim_s / r.recorder_stepping_s) : "-";
    const std::string cpu =
        r.plant_cpu_ms > 0
            ? num("%.2f", r.plant_cpu_ms) + ", " + num("%.2f", r.agents_cpu_ms) + ", " +
                  num("%.2f", r.controller_cpu_ms) + ", " + num("%.2f", r.recorder_cpu_ms)
            : std::string("-");
    std::printf(
        "| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        r.turbines, r.references.c_str(), r.mode.c_str(), rtf.c_str(), rtf_recorder.c_str(),
        num("%.3f", r.step.mean_ms).c_str(), num("%.3f", r.step.median_ms).c_str(),
        num("%.3f", r.step.p99_ms).c_str(), num("%.2f", r.step.max_ms).c_str(),
        r.mode == "inproc" ? "-" : num("%.2f", r.join_s).c_str(),
        r.agent_hwm_kib_max ? num("%.1f", r.agent_hwm_kib_max / 1024.0).c_str() : "-",
        r.plant_hwm_kib ? num("%.1f", r.plant_hwm_kib / 1024.0).c_str() : "-",
        r.same_hash ? (*r.same_hash ? "yes" : "NO") : "-", cpu.c_str(),
        r.switches_per_step > 0 ? num("%.0f", r.switches_per_step).c_str() : "-",
        r.datagrams_per_step > 0 ? num("%.0f", r.datagrams_per_step).c_str() : "-");
  }
  if (!pings.empty()) {
    std::printf(
        "\nBare ping-pong over the Bus (two processes, the project's QoS; echo on the receive "
        "thread: the floor of one exchange, as a step makes it; on the app thread: with two "
        "thread switches more)\n");
    std::printf(
        "| vendor | echo | RTT p50 ms | RTT p99 ms | RTT mean ms | RTT max ms |"
        " 1-turbine step p50 / RTT p50 | step mean / RTT mean |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& p : pings) {
      if (!p.ok) {
        std::printf("| %s | %s | failed ||||||\n", p.vendor.c_str(), echo_name(p.echo));
        continue;
      }
      std::string ratio_p50 = "-", ratio_mean = "-";
      for (const auto& r : runs) {
        if (r.mode.substr(0, r.mode.find('+')) != p.vendor || r.turbines != 1 || !r.ok ||
            r.references != references.front())
          continue;
        ratio_p50 = num("%.2f", r.step.median_ms / p.rtt.median_ms);
        ratio_mean = num("%.2f", r.step.mean_ms / p.rtt.mean_ms);
      }
      std::printf("| %s | %s | %s | %s | %s | %s | %s | %s |\n", p.vendor.c_str(),
                  echo_name(p.echo), num("%.3f", p.rtt.median_ms).c_str(),
                  num("%.3f", p.rtt.p99_ms).c_str(), num("%.3f", p.rtt.mean_ms).c_str(),
                  num("%.2f", p.rtt.max_ms).c_str(), ratio_p50.c_str(), ratio_mean.c_str());
    }
  }

  // The JSON file, also the plot's input (in the work folder when only --plot is given).
  const fs::path json_file = !json_s.empty() ? fs::path(json_s) : work / "cosim_scaling.json";
  bool written = true;  // the JSON file and the plot asked for
  if (!json_s.empty() || !plot_s.empty()) {
    nlohmann::json j;
    if (duration_s > 0) j["duration_s"] = duration_s;
    for (const auto& r : runs) {
      nlohmann::json x = {{"turbines", r.turbines},
                          {"mode", r.mode},
                          {"references", r.references},
                          {"ok", r.ok},
                          {"failure", r.failure},
                          {"steps", r.steps},
                          {"simulated_s", r.dt_s * static_cast<double>(r.steps)},
                          {"stepping_s", r.stepping_s},
                          {"recorder_stepping_s", r.recorder_stepping_s},
                          {"join_s", r.join_s},
                          {"step_mean_ms", r.step.mean_ms},
                          {"step_p50_ms", r.step.median_ms},
                          {"step_p99_ms", r.step.p99_ms},
                          {"step_max_ms", r.step.max_ms},
                          {"agent_vmhwm_kib_max", r.agent_hwm_kib_max},
                          {"agent_vmhwm_kib_median", r.agent_hwm_kib_median},
                          {"plant_vmhwm_kib", r.plant_hwm_kib},
                          {"farm_controller_vmhwm_kib", r.controller_hwm_kib},
                          {"plant_cpu_ms_per_step", r.plant_cpu_ms},
                          {"agents_cpu_ms_per_step", r.agents_cpu_ms},
                          {"farm_controller_cpu_ms_per_step", r.controller_cpu_ms},
                          {"recorder_cpu_ms_per_step", r.recorder_cpu_ms},
                          {"context_switches_per_step", r.switches_per_step},
                          {"udp_datagrams_per_step", r.datagrams_per_step}};
      if (r.same_hash) x["same_hash_as_inproc"] = *r.same_hash;
      j["runs"].push_back(x);
    }
    for (const auto& p : pings)
      j["ping_pong"].push_back({{"vendor", p.vendor},
                                {"echo", echo_name(p.echo)},
                                {"ok", p.ok},
                                {"round_trips", p.round_trips},
                                {"rtt_p50_ms", p.rtt.median_ms},
                                {"rtt_p99_ms", p.rtt.p99_ms},
                                {"rtt_mean_ms", p.rtt.mean_ms},
                                {"rtt_max_ms", p.rtt.max_ms}});
    std::ofstream out(json_file);
    out << j.dump(2) << "\n";
    out.close();
    if (!out) {
      std::fprintf(stderr, "cosim_scaling: cannot write %s\n", json_file.string().c_str());
      written = false;
    }
  }
  if (!plot_s.empty() && written) {
    const fs::path script = fs::path(FARM_SOURCE_DIR) / "scripts" / "plot_cosim_scaling.py";
    written = sim::run_python_script(script, {json_file.string(), plot_s});
    if (written)
      std::printf("\nplot: %s\n", plot_s.c_str());
    else
      std::fprintf(stderr, "cosim_scaling: %s did not draw %s\n", script.string().c_str(),
                   plot_s.c_str());
  }
  if (!keep) {
    std::error_code ec;
    fs::remove_all(work, ec);
  } else {
    std::printf("\nwork folder: %s\n", work.string().c_str());
  }
  bool all_ok = true;
  for (const auto& r : runs) all_ok = all_ok && r.ok && (!r.same_hash || *r.same_hash);
  return all_ok && written ? 0 : 1;
}
