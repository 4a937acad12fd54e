// `farmsim run SCENARIO`: a farm scenario runs over DDS by default, a single-turbine one in this
// process; the options below shape the multi-process run.
#include <stdlib.h>

#include <chrono>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"
#include "farmsim/commands/run_modes.h"
#include "farmsim/lib/cosim/launcher.h"
#include "farmsim/lib/scenario.h"
#include "farmsim/lib/security/security_init.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class RunCommand final : public Command {
 public:
  explicit RunCommand(CLI::App& parent)
      : Command(parent.add_subcommand(
            "run",
            "run a scenario and write its results folder: a farm scenario runs as a "
            "multi-process co-simulation over DDS by default (plant, one agent per turbine, farm "
            "controller, recorder), or in one process with --transport inproc")) {
    app_->add_option("scenario", scenario_file_, "scenario YAML")->required();
    app_->add_option("--out", output_.out_dir, "results folder (default results/<scenario name>)");
    app_->add_flag("--no-plots", no_plots_, "skip the PNG plots");
    app_->add_flag("--quiet", output_.quiet, "no progress bar and no summary lines");
    app_->add_flag("--force", output_.force,
                   "run past the budget of steps and output size "
                   "(docs/configuration.md)");
    app_->add_option("--transport", transport_,
                     "inproc | dds (default: dds for farm scenarios, inproc for single-turbine "
                     "ones)")
        ->check(CLI::IsMember({"inproc", "dds"}));
    add_dds_options();
    add_timing_options();
    app_->add_option("--inject-agent-crash", crash_agents_,
                     "fault injection: TURBINE:STEP, that agent kills itself (SIGKILL) at that "
                     "step; TURBINE:leave, it aborts (SIGABRT) when it leaves a completed run")
        ->group("Fault injection")
        ->delimiter(',');
  }

  int run() override {
    output_.plots = !no_plots_;
    output_.run_id = launch_.run_id;
    sim::LaunchOptions launch = launch_options();
    if (launch.settings.real_time && transport_ == "inproc")
      throw core::ConfigError("command line", "--real-time",
                              "--transport dds: real time paces processes that can be lost; an "
                              "in-process run has none");
    const bool farm = sim::is_farm_scenario(scenario_file_);
    if (!farm || transport_ == "inproc") refuse_dds_options(farm);
    if (!farm) {
      if (transport_ == "dds")
        throw core::ConfigError(scenario_file_.string(), "farm",
                                "a farm scenario for --transport dds (a single-turbine scenario "
                                "runs in-process; a farm of one turbine runs over DDS)");
      return run_single_turbine(scenario_file_, output_);
    }
    if (transport_ == "inproc") return run_farm_in_process(scenario_file_, output_);
    if (!secure_ && !security_dir_.empty())
      throw core::ConfigError("command line", "--security", "--secure with it");
    if (secure_ && security_dir_.empty()) return run_with_fresh_security(launch);
    if (secure_) launch.security_dir = security_dir_;
    return run_farm_over_dds(scenario_file_, output_, launch);
  }

 private:
  // --secure without --security: a set made for this run only (its CA keys included), in a
  // private temporary folder removed when the run ends.
  int run_with_fresh_security(sim::LaunchOptions launch) const {
    std::string pattern = (fs::temp_directory_path() / "farmsim-security-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot make a temporary folder for the run's security files");
    const fs::path dir = pattern;
    struct Remove {
      fs::path dir;
      ~Remove() {
        std::error_code ec;
        fs::remove_all(dir, ec);
      }
    } remove{dir};
    sim::SecurityInitOptions init;
    init.dir = dir / "files";
    init.valid_days = 1;
    init.observers = launch.settings.observers;
    const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file_);
    init.mixed_vendors = sim::mixes_vendors(launch, scenario.farm.turbines.size());
    sim::init_security(scenario, init);
    launch.security_dir = init.dir;
    return run_farm_over_dds(scenario_file_, output_, launch);
  }

  void add_dds_options() {
    app_->add_option("--dds", launch_.vendor,
                     "DDS vendor of every process: cyclone | fast | mixed (alternating)")
        ->check(CLI::IsMember({"cyclone", "fast", "mixed"}))
        ->capture_default_str();
    for (auto [flag, target] : {std::pair{"--dds-plant", &launch_.plant_vendor},
                                {"--dds-agents", &launch_.agents_vendor},
                                {"--dds-farm-controller", &launch_.farm_controller_vendor},
                                {"--dds-recorder", &launch_.recorder_vendor}}) {
      app_->add_option_function<std::string>(
              flag, [target = target](const std::string& v) { *target = v; },
              "vendor of this role's processes (overrides --dds): cyclone | fast")
          ->check(CLI::IsMember({"cyclone", "fast"}));
    }
    app_->add_option("--domain", domain_id_,
                     "DDS domain id (default: a free one, leased for the run)")
        ->check(CLI::Range(0, transport::kMaxDomainId));
    app_->add_option("--run-id", launch_.run_id,
                     "run id, recorded in the manifest (default: scenario name and pid)");
    app_->add_option("--network", network_,
                     "DDS discovery of every process: loopback (this host only), peers, "
                     "multicast")
        ->check(CLI::IsMember({"loopback", "peers", "multicast"}))
        ->capture_default_str();
    app_->add_option("--peers", launch_.peers,
                     "hosts to discover with --network peers (IPv4 or names), comma separated")
        ->delimiter(',');
    app_->add_option("--observers", launch_.settings.observers,
                     "extra TurbineStatus subscribers to wait for before the start")
        ->check(CLI::Range(0, 64));
    app_->add_flag("--secure", secure_,
                   "DDS Security: every process authenticates, is access-controlled and encrypts "
                   "or signs (docs/security.md); with the files of --security DIR, or a fresh set "
                   "made for this run and removed after it");
    app_->add_option("--security", security_dir_,
                     "the folder of `farmsim security init DIR SCENARIO` (with --secure)");
    app_->add_option("--agent-nice", launch_.agent_nice,
                     "how much lower the agents' CPU priority is than the plant's, the farm "
                     "controller's and the recorder's (nice increment, 0: the same; default " +
                         std::to_string(sim::kDefaultAgentNice) +
                         ", or 0 in a secured run with a Fast DDS process and RTPS protection)")
        ->check(CLI::Range(0, 19));
    app_->add_option("--external", external_,
                     "participants not started here (started elsewhere): plant, "
                     "farm_controller, agents, agent:N")
        ->delimiter(',');
  }

  void add_timing_options() {
    app_->add_option("--start-timeout-s", start_timeout_s_,
                     "how long to wait for every participant at the start (default 120, and 4 s "
                     "per turbine for farms of more than 30: discovery grows with the farm)")
        ->check(CLI::PositiveNumber);
    app_->add_option("--step-timeout-s", step_timeout_s_,
                     "how long a step may wait for a participant before the run fails (default "
                     "30; real time: how long without a sign of the plant)")
        ->check(CLI::PositiveNumber);
    app_->add_flag("--real-time", launch_.settings.real_time,
                   "real-time mode (DDS only): steps paced to the wall clock, late inputs held "
                   "and counted, lost agents and farm controller survived (scenario `real_time:` "
                   "block)");
  }

  // An option that shapes the run over DDS means nothing to a run in this process: refused, so
  // that a user who asked for it learns that it did not happen.
  void refuse_dds_options(bool farm) const {
    for (const char* option :
         {"--dds", "--dds-plant", "--dds-agents", "--dds-farm-controller", "--dds-recorder",
          "--domain", "--network", "--peers", "--observers", "--external", "--inject-agent-crash",
          "--start-timeout-s", "--step-timeout-s", "--real-time", "--secure", "--security",
          "--agent-nice"}) {
      if (app_->count(option) > 0)
        throw core::ConfigError("command line", option,
                                std::string("an option of farm runs over DDS; this run is ") +
                                    (farm ? "in one process (--transport inproc)"
                                          : "a single-turbine scenario, run in one process"));
    }
  }

  // The launcher's options from the parsed command line; a bad value is a ConfigError.
  sim::LaunchOptions launch_options() const {
    sim::LaunchOptions launch = launch_;
    if (domain_id_ >= 0) launch.domain_id = domain_id_;
    launch.network = transport::parse_network(network_);
    if (launch.network == transport::Network::kPeers && launch.peers.empty())
      throw core::ConfigError("command line", "--peers", "a list of hosts for --network peers");
    for (const auto& e : external_) {
      if (e != "plant" && e != "farm_controller" && e != "agents" && e.rfind("agent:", 0) != 0)
        throw core::ConfigError("command line", "--external",
                                "plant, farm_controller, agents or agent:N, got '" + e + "'");
      launch.external.insert(e);
    }
    for (const auto& c : crash_agents_) add_crash(launch, c);
    launch.settings.start_timeout =
        std::chrono::nanoseconds(static_cast<long long>(start_timeout_s_ * 1e9));  // 0: auto
    launch.settings.step_timeout =
        std::chrono::nanoseconds(static_cast<long long>(step_timeout_s_ * 1e9));
    return launch;
  }

  static void add_crash(sim::LaunchOptions& launch, const std::string& c) {
    const auto colon = c.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument(c);
      const auto turbine = static_cast<std::uint16_t>(std::stoi(c.substr(0, colon)));
      const std::string when = c.substr(colon + 1);
      if (when == "leave")
        launch.agent_abort_when_leaving.insert(turbine);
      else
        launch.agent_crash_at_step[turbine] = std::stol(when);
    } catch (const std::exception&) {
      throw core::ConfigError("command line", "--inject-agent-crash",
                              "TURBINE:STEP or TURBINE:leave, got '" + c + "'");
    }
  }

  fs::path scenario_file_;
  RunOutput output_;
  bool no_plots_ = false;
  std::string transport_;
  sim::LaunchOptions launch_;
  double start_timeout_s_ = 0;  // 0: sim::default_start_timeout
  double step_timeout_s_ = 30;
  int domain_id_ = -1;
  std::string network_ = "loopback";
  std::vector<std::string> external_;
  std::vector<std::string> crash_agents_;
  bool secure_ = false;
  fs::path security_dir_;
};

}  // namespace

std::unique_ptr<Command> add_run_command(CLI::App& app) {
  return std::make_unique<RunCommand>(app);
}

}  // namespace farm::cli
