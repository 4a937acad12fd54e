// `farmsim deploy compose|k8s`: the deployment generators' command line (farmsim/lib/deploy).
#include "farmsim/commands/command.h"
#include "farmsim/lib/deploy/deploy_cli.h"

namespace farm::cli {
namespace {

class DeployCommand final : public Command {
 public:
  explicit DeployCommand(CLI::App& parent) : Command(nullptr), deploy_(parent) {}

  bool selected() const override { return deploy_.parsed(); }
  int run() override { return deploy_.run(); }

 private:
  sim::deploy::DeployCli deploy_;  // it adds the `deploy` subcommand and its options
};

}  // namespace

std::unique_ptr<Command> add_deploy_command(CLI::App& app) {
  return std::make_unique<DeployCommand>(app);
}

}  // namespace farm::cli
