// farmsim's command list: the order here is the order of the help text.
#include "farmsim/commands/command.h"

namespace farm::cli {

Commands add_all_commands(CLI::App& app) {
  Commands c;
  c.push_back(add_run_command(app));
  c.push_back(add_import_rosco_performance_command(app));
  c.push_back(add_import_signal_command(app));
  c.push_back(add_trim_command(app));
  c.push_back(add_identify_command(app));
  c.push_back(add_tune_estimator_command(app));
  CLI::App* study = app.add_subcommand("study", "parameter studies");
  study->require_subcommand(1);
  c.push_back(add_study_table2_command(*study));
  c.push_back(add_study_thrust_margin_command(*study));
  c.push_back(add_study_wake_models_command(*study));
  c.push_back(add_steady_command(app));
  c.push_back(add_study_redistribution_command(*study));
  c.push_back(add_deploy_command(app));
  c.push_back(add_security_command(app));
  return c;
}

}  // namespace farm::cli
