// farmsim: the command-line front end. Each subcommand lives in farmsim/commands/; here the
// parse and the exit codes: 0 done, 2 bad input (a config, an option, an argument), 1 any other
// failure; a command may return its own (run: 130 when interrupted; identify: 3 when the margins
// are short).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"

int main(int argc, char** argv) {
  CLI::App app{"farmsim: wind-farm co-simulation with load-constrained turbine control"};
  app.require_subcommand(1);
  const farm::cli::Commands commands = farm::cli::add_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help is a success; any argument error is bad input, exit 2 as for a bad config.
    return app.exit(e) == 0 ? 0 : farm::core::kConfigErrorExitCode;
  }
  try {
    for (const auto& command : commands)
      if (command->selected()) return command->run();
  } catch (const farm::core::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return farm::core::kConfigErrorExitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
