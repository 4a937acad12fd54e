#pragma once
// One farmsim subcommand: it declares its options on the command line when it is made, and runs
// when the parse selected it. Errors are exceptions: core::ConfigError for bad input (exit 2 where
// main catches it), anything else exit 1; a command's own return value is its exit code.
#include <CLI/CLI.hpp>

#include <memory>
#include <vector>

namespace farm::cli {

class Command {
 public:
  virtual ~Command() = default;
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;

  virtual bool selected() const { return app_->parsed(); }
  virtual int run() = 0;

 protected:
  explicit Command(CLI::App* app) : app_(app) {}
  CLI::App* app_;
};

using Commands = std::vector<std::unique_ptr<Command>>;

// Each adds its subcommand (and its options) to the parent and returns it.
std::unique_ptr<Command> add_run_command(CLI::App& app);
std::unique_ptr<Command> add_import_rosco_performance_command(CLI::App& app);
std::unique_ptr<Command> add_import_signal_command(CLI::App& app);
std::unique_ptr<Command> add_trim_command(CLI::App& app);
std::unique_ptr<Command> add_identify_command(CLI::App& app);
std::unique_ptr<Command> add_tune_estimator_command(CLI::App& app);
std::unique_ptr<Command> add_steady_command(CLI::App& app);
std::unique_ptr<Command> add_deploy_command(CLI::App& app);
std::unique_ptr<Command> add_security_command(CLI::App& app);
// `study` is a parent: these add to its subcommand.
std::unique_ptr<Command> add_study_table2_command(CLI::App& study);
std::unique_ptr<Command> add_study_thrust_margin_command(CLI::App& study);
std::unique_ptr<Command> add_study_wake_models_command(CLI::App& study);
std::unique_ptr<Command> add_study_redistribution_command(CLI::App& study);

// Every command of farmsim, in the order of its help text.
Commands add_all_commands(CLI::App& app);

}  // namespace farm::cli
