#pragma once
// ServiceRuntime: what every co-simulation service process (farm_plant, turbine_agent,
// farm_controller) shares around its role's loop: the command line, the bus and the
// participant, the shutdown signals and the exit codes. Every option can also come from a config
// file (--config FILE, TOML/INI with the options' long names as keys) and the DDS ones from the
// environment (FARM_DDS_VENDOR, FARM_DDS_DOMAIN, FARM_RUN_ID). SIGINT and SIGTERM end a run
// cleanly: the process stops waiting, announces it is leaving, deletes its DDS entities and
// exits 130.
//
// Exit codes: 0 run completed; 1 run failed or aborted (a Stop, a timeout); 2 bad configuration
// or command line; 130 interrupted.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/participant.h"
#include "transport/service/service_settings.h"

namespace farm::transport::service {

// What a role gives the runtime once its scenario is loaded.
struct ServicePlan {
  std::uint64_t scenario_hash = 0;  // announced to the conductor
  // Per-turbine routing (BusOptions::turbines): the turbines whose samples this process reads
  // or writes.
  std::vector<std::uint16_t> turbines;
  // The role's loop; throws lockstep::RunAborted when the run ends early.
  std::function<void(lockstep::Participant&)> loop;
};

class ServiceRuntime {
 public:
  // `description` heads --help. An agent also takes --turbine-id and the fault-injection options.
  ServiceRuntime(Role role, std::string description);

  // Parses the command line; returns the exit code when the process is to end at once (--help,
  // a bad option).
  std::optional<int> parse(int argc, char** argv);

  const std::string& scenario_file() const { return scenario_file_; }
  std::uint16_t turbine_id() const { return static_cast<std::uint16_t>(turbine_id_); }
  const ServiceSettings& settings() const { return settings_; }

  // Runs the process after parse(): `prepare` loads the scenario (a core::ConfigError is exit
  // 2), then the bus and the participant are made and the plan's loop runs. Returns the exit code.
  int run(const std::function<ServicePlan()>& prepare);

 private:
  Role role_;
  lockstep::ShutdownSignals signals_;
  CLI::App app_;
  std::string scenario_file_;
  int turbine_id_ = 0;
  std::string vendor_;
  int domain_ = 0;
  std::string network_ = "loopback";
  std::vector<std::string> peers_;
  int participants_per_host_ = kDefaultParticipantsPerHost;
  int participant_index_ = kAutoParticipantIndex;
  std::vector<int> announce_to_;
  std::string run_id_;
  double start_timeout_s_ = 120, step_timeout_s_ = 30;
  ServiceSettings settings_;
  std::string log_level_ = "info";
  bool secure_ = false;       // --secure: DDS Security with the files in security_dir_
  std::string security_dir_;  // --security DIR (farmsim security init)
};

}  // namespace farm::transport::service
