#include "farmsim/lib/cosim/service_main.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <map>

#include "core/config/config_error.h"
#include "farmsim/lib/cosim/services.h"
#include "farmsim/lib/farm_scenario.h"

namespace farm::sim {

using transport::Role;

namespace {
const char* description(Role role) {
  switch (role) {
    case Role::kPlant:
      return "farm_plant: the plant of a lock-step farm co-simulation over DDS (wind, wakes, every "
             "turbine's dynamics). Publishes TurbineMeasurement, TurbineTrim, and PlantRecord "
             "(lock-step) or PlantTruth (real time); integrates each step once every turbine's "
             "TurbineCommand is in.";
    case Role::kAgent:
      return "turbine_agent: one turbine's controller in a lock-step farm co-simulation over DDS "
             "(switching thrust tracking + APC-pitch down-regulation, I&I wind estimator). "
             "Reads its TurbineMeasurement and FarmReference, publishes TurbineCommand and "
             "TurbineStatus.";
    case Role::kFarmController:
      return "farm_controller: the farm controller of a lock-step co-simulation over DDS. Reads "
             "every TurbineStatus, publishes each turbine's FarmReference (power reference and "
             "thrust limit) every M steps and the FarmStatus, and (lock-step) every step's "
             "statuses to the recorder in StatusRecord blocks.";
    default:
      return "farm co-simulation service";
  }
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}
}  // namespace

int service_main(int argc, char** argv, Role role) {
  transport::lockstep::ShutdownSignals signals;
  CLI::App app{description(role)};
  app.set_config("--config", "", "read options from a TOML/INI file (keys: the long option names)");
  std::string scenario_file;
  int turbine_id = 0;
  std::string vendor = env_or("FARM_DDS_VENDOR", "cyclone");
  int domain = std::atoi(env_or("FARM_DDS_DOMAIN", "0").c_str());
  std::string network = "loopback";
  std::vector<std::string> peers;
  int participants_per_host = transport::kDefaultParticipantsPerHost;
  int participant_index = transport::kAutoParticipantIndex;
  std::vector<int> announce_to;
  std::string run_id = env_or("FARM_RUN_ID", "farm");
  double start_timeout_s = 120, step_timeout_s = 30;
  ServiceSettings settings;
  std::string log_level = "info";
  app.add_option("--scenario", scenario_file, "farm scenario YAML (configs/scenarios/...)")
      ->required()
      ->check(CLI::ExistingFile);
  if (role == Role::kAgent)
    app.add_option("--turbine-id", turbine_id, "the farm's turbine id (1-based)")
        ->required()
        ->check(CLI::Range(1, 65535));
  app.add_option("--dds", vendor, "DDS implementation: fast | cyclone (env FARM_DDS_VENDOR)")
      ->check(CLI::IsMember({"fast", "cyclone"}))
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (env FARM_DDS_DOMAIN)")
      ->check(CLI::Range(0, transport::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--network", network, "loopback | peers | multicast")
      ->check(CLI::IsMember({"loopback", "peers", "multicast"}))
      ->capture_default_str();
  app.add_option("--peers", peers, "hosts to discover (network peers), comma separated")
      ->delimiter(',');
  app.add_option("--participants-per-host", participants_per_host,
                 "participant indices probed per host (every process of the run on one host)")
      ->check(CLI::Range(1, transport::kMaxParticipantsPerHost))
      ->capture_default_str();
  app.add_option("--participant-index", participant_index,
                 "this process's DDS participant index (its ports); -1: the lowest free")
      ->check(CLI::Range(transport::kAutoParticipantIndex, transport::kMaxParticipantsPerHost - 1))
      ->capture_default_str();
  app.add_option("--announce-to", announce_to,
                 "participant indices to announce this process to, comma separated (default: "
                 "every index up to --participants-per-host; farmsim run gives an agent the "
                 "plant's, the farm controller's and the recorder's)")
      ->delimiter(',')
      ->check(CLI::Range(0, transport::kMaxParticipantsPerHost - 1));
  app.add_option("--run-id", run_id, "the run this process belongs to (env FARM_RUN_ID)")
      ->capture_default_str();
  app.add_option("--observers", settings.observers,
                 "extra TurbineStatus subscribers the run waits for")
      ->check(CLI::Range(0, 64));
  app.add_option("--start-timeout-s", start_timeout_s,
                 "how long to wait for the other participants and the Start")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--step-timeout-s", step_timeout_s,
                 "how long a step may wait for its inputs before the run fails (real time: how "
                 "long an agent or the farm controller goes without a sign of the plant)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace | debug | info | warn | error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_flag("--real-time", settings.real_time,
               "real-time mode: steps paced to the wall clock, late inputs held and counted, lost "
               "agents and farm controller survived (every process of the run, or none)");
  if (role == Role::kAgent)
    app.add_option("--crash-at-step", settings.crash_at_step,
                   "fault injection: kill this process (SIGKILL) at this step")
        ->group("Fault injection");
  if (role == Role::kAgent)
    app.add_flag("--abort-when-leaving", settings.abort_when_leaving,
                 "fault injection: after a completed run, abort (SIGABRT, no core dump) instead "
                 "of deleting the DDS entities")
        ->group("Fault injection");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : core::kConfigErrorExitCode;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  settings.start_timeout = std::chrono::nanoseconds(static_cast<long long>(start_timeout_s * 1e9));
  settings.step_timeout = std::chrono::nanoseconds(static_cast<long long>(step_timeout_s * 1e9));

  transport::lockstep::Identity identity;
  identity.role = role;
  identity.turbine_id = static_cast<std::uint16_t>(turbine_id);
  identity.run_id = run_id;
  identity.name = role == Role::kAgent ? "agent of turbine " + std::to_string(turbine_id)
                                       : std::string(transport::lockstep::role_name(role));
  try {
    const FarmScenario scenario = load_farm_scenario(scenario_file);
    identity.scenario_hash = scenario_hash(scenario);
    if (role == Role::kAgent) {
      bool found = false;
      for (auto id : turbine_ids(scenario)) found = found || id == turbine_id;
      if (!found)
        throw core::ConfigError("command line", "--turbine-id",
                                "a turbine of the farm (1.." +
                                    std::to_string(scenario.farm.turbines.size()) + "), got " +
                                    std::to_string(turbine_id));
    }
    transport::BusOptions options;
    options.vendor = transport::parse_vendor(vendor);
    options.domain_id = domain;
    options.network = transport::parse_network(network);
    options.peers = peers;
    options.participants_per_host = participants_per_host;
    options.participant_index = participant_index;
    options.announce_to = announce_to;
    options.participant_name = identity.name;
    // Per-turbine routing (transport/bus.h): an agent reads its own turbine's measurements,
    // trims and references only; the plant and the farm controller write every turbine's.
    options.turbines = role == Role::kAgent ? std::vector<std::uint16_t>{identity.turbine_id}
                                            : turbine_ids(scenario);
    options.real_time = settings.real_time;
    auto bus = transport::make_bus(options);
    const transport::lockstep::AttachedBus attached(&signals, bus.get());
    transport::lockstep::Participant participant(*bus, identity, &signals.requested());
    int rc = 0;
    try {
      if (role == Role::kPlant) run_plant_service(participant, scenario, settings);
      if (role == Role::kAgent) run_agent_service(participant, scenario, settings);
      if (role == Role::kFarmController)
        run_farm_controller_service(participant, scenario, settings);
      spdlog::info("{}: run {} completed", identity.name, run_id);
      if (settings.abort_when_leaving) {
        spdlog::warn("{}: fault injection: aborting instead of leaving", identity.name);
        const rlimit no_core{0, 0};
        ::setrlimit(RLIMIT_CORE, &no_core);
        std::abort();
      }
    } catch (const transport::lockstep::RunAborted& e) {
      if (e.reason() == transport::StopReason::kInterrupted) {
        spdlog::warn("{}: interrupted (signal {}), leaving", identity.name,
                     signals.signal_number());
        if (settings.real_time && role != Role::kPlant) {
          // A lost agent or farm controller is survived in real time: leave, stop nobody.
          participant.announce(transport::ParticipantState::kLeaving, e.step());
        } else {
          participant.fail(transport::StopReason::kInterrupted, identity.name + " interrupted",
                           e.step());
        }
        rc = 130;
      } else {
        spdlog::error("{}: run ended at step {}: {}", identity.name, e.step(), e.what());
        rc = 1;
      }
    }
    return rc;
  } catch (const core::ConfigError& e) {
    spdlog::error("{}", e.what());
    return core::kConfigErrorExitCode;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", identity.name, e.what());
    return 1;
  }
}

}  // namespace farm::sim
