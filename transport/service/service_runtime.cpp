#include "transport/service/service_runtime.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <utility>

#include "core/config/config_error.h"

namespace farm::transport::service {

namespace {
std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}
}  // namespace

ServiceRuntime::ServiceRuntime(Role role, std::string description)
    : role_(role),
      app_(std::move(description)),
      vendor_(env_or("FARM_DDS_VENDOR", "cyclone")),
      domain_(std::atoi(env_or("FARM_DDS_DOMAIN", "0").c_str())),
      run_id_(env_or("FARM_RUN_ID", "farm")) {
  auto& app = app_;
  app.set_config("--config", "", "read options from a TOML/INI file (keys: the long option names)");
  app.add_option("--scenario", scenario_file_, "farm scenario YAML (configs/scenarios/...)")
      ->required()
      ->check(CLI::ExistingFile);
  if (role == Role::kAgent)
    app.add_option("--turbine-id", turbine_id_, "the farm's turbine id (1-based)")
        ->required()
        ->check(CLI::Range(1, 65535));
  app.add_option("--dds", vendor_, "DDS implementation: fast | cyclone (env FARM_DDS_VENDOR)")
      ->check(CLI::IsMember({"fast", "cyclone"}))
      ->capture_default_str();
  app.add_option("--domain", domain_, "DDS domain id (env FARM_DDS_DOMAIN)")
      ->check(CLI::Range(0, kMaxDomainId))
      ->capture_default_str();
  app.add_option("--network", network_, "loopback | peers | multicast")
      ->check(CLI::IsMember({"loopback", "peers", "multicast"}))
      ->capture_default_str();
  app.add_option("--peers", peers_, "hosts to discover (network peers), comma separated")
      ->delimiter(',');
  app.add_option("--participants-per-host", participants_per_host_,
                 "participant indices probed per host (every process of the run on one host)")
      ->check(CLI::Range(1, kMaxParticipantsPerHost))
      ->capture_default_str();
  app.add_option("--participant-index", participant_index_,
                 "this process's DDS participant index (its ports); -1: the lowest free")
      ->check(CLI::Range(kAutoParticipantIndex, kMaxParticipantsPerHost - 1))
      ->capture_default_str();
  app.add_option("--announce-to", announce_to_,
                 "participant indices to announce this process to, comma separated (default: "
                 "every index up to --participants-per-host; farmsim run gives an agent the "
                 "plant's, the farm controller's and the recorder's)")
      ->delimiter(',')
      ->check(CLI::Range(0, kMaxParticipantsPerHost - 1));
  app.add_option("--run-id", run_id_, "the run this process belongs to (env FARM_RUN_ID)")
      ->capture_default_str();
  app.add_option("--observers", settings_.observers,
                 "extra TurbineStatus subscribers the run waits for")
      ->check(CLI::Range(0, 64));
  app.add_option("--start-timeout-s", start_timeout_s_,
                 "how long to wait for the other participants and the Start")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--step-timeout-s", step_timeout_s_,
                 "how long a step may wait for its inputs before the run fails (real time: how "
                 "long an agent or the farm controller goes without a sign of the plant)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level_, "trace | debug | info | warn | error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_flag("--real-time", settings_.real_time,
               "real-time mode: steps paced to the wall clock, late inputs held and counted, lost "
               "agents and farm controller survived (every process of the run, or none)");
  app.add_flag("--secure", secure_,
               "DDS Security: authenticate, sign or encrypt and check permissions with the files "
               "of this participant in --security DIR (farmsim security init)");
  app.add_option("--security", security_dir_,
                 "the folder made by `farmsim security init` (with --secure)");
  if (role == Role::kAgent)
    app.add_option("--crash-at-step", settings_.crash_at_step,
                   "fault injection: kill this process (SIGKILL) at this step")
        ->group("Fault injection");
  if (role == Role::kAgent)
    app.add_flag("--abort-when-leaving", settings_.abort_when_leaving,
                 "fault injection: after a completed run, abort (SIGABRT, no core dump) instead "
                 "of deleting the DDS entities")
        ->group("Fault injection");
}

std::optional<int> ServiceRuntime::parse(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app_.exit(e);
    return rc == 0 ? 0 : core::kConfigErrorExitCode;
  }
  spdlog::set_level(spdlog::level::from_str(log_level_));
  if (secure_ != !security_dir_.empty()) {
    spdlog::error("command line: --secure and --security DIR go together");
    return core::kConfigErrorExitCode;
  }
  settings_.start_timeout =
      std::chrono::nanoseconds(static_cast<long long>(start_timeout_s_ * 1e9));
  settings_.step_timeout = std::chrono::nanoseconds(static_cast<long long>(step_timeout_s_ * 1e9));
  return std::nullopt;
}

int ServiceRuntime::run(const std::function<ServicePlan()>& prepare) {
  lockstep::Identity identity;
  identity.role = role_;
  identity.turbine_id = turbine_id();
  identity.run_id = run_id_;
  identity.name = role_ == Role::kAgent ? "agent of turbine " + std::to_string(turbine_id_)
                                        : std::string(lockstep::role_name(role_));
  try {
    const ServicePlan plan = prepare();
    identity.scenario_hash = plan.scenario_hash;
    BusOptions options;
    options.vendor = parse_vendor(vendor_);
    options.domain_id = domain_;
    options.network = parse_network(network_);
    options.peers = peers_;
    options.participants_per_host = participants_per_host_;
    options.participant_index = participant_index_;
    options.announce_to = announce_to_;
    options.participant_name = identity.name;
    options.turbines = plan.turbines;
    options.real_time = settings_.real_time;
    if (secure_)
      options.security =
          security_files(security_dir_, security_participant_name(role_, turbine_id()));
    auto bus = make_bus(options);
    const lockstep::AttachedBus attached(&signals_, bus.get());
    lockstep::Participant participant(*bus, identity, &signals_.requested());
    int rc = 0;
    try {
      plan.loop(participant);
      spdlog::info("{}: run {} completed", identity.name, run_id_);
      if (settings_.abort_when_leaving) {
        spdlog::warn("{}: fault injection: aborting instead of leaving", identity.name);
        const rlimit no_core{0, 0};
        ::setrlimit(RLIMIT_CORE, &no_core);
        std::abort();
      }
    } catch (const lockstep::RunAborted& e) {
      if (e.reason() == StopReason::kInterrupted) {
        spdlog::warn("{}: interrupted (signal {}), leaving", identity.name,
                     signals_.signal_number());
        if (settings_.real_time && role_ != Role::kPlant) {
          // A lost agent or farm controller is survived in real time: leave, stop nobody.
          participant.announce(ParticipantState::kLeaving, e.step());
        } else {
          participant.fail(StopReason::kInterrupted, identity.name + " interrupted", e.step());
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

}  // namespace farm::transport::service
