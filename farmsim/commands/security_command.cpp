// `farmsim security init DIR SCENARIO`: the CAs, identities, governance and permissions of a
// secured run (farmsim/lib/security/security_init.h), for `farmsim run --secure --security DIR`.
#include <cstdio>

#include "farmsim/commands/command.h"
#include "farmsim/lib/security/security_init.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class SecurityCommand final : public Command {
 public:
  explicit SecurityCommand(CLI::App& parent)
      : Command(parent.add_subcommand("security", "DDS Security: certificates and permissions")),
        init_(*app_->add_subcommand(
            "init",
            "make the CAs, one identity and permissions per participant of a scenario's run and "
            "the signed governance (docs/security.md)")) {
    app_->require_subcommand(1);
    init_.add_option("dir", options_.dir, "the new folder")->required();
    init_.add_option("scenario", scenario_file_, "farm scenario YAML")->required();
    init_.add_option("--observers", options_.observers, "observer identities to make (read only)")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    init_
        .add_option("--valid-days", options_.valid_days,
                    "days the certificates and permissions are valid from now")
        ->check(CLI::Range(1, 36500))
        ->capture_default_str();
    init_
        .add_option("--protection", protection_,
                    "payload protection of every topic: encrypt (AES-GCM) or sign (GMAC)")
        ->check(CLI::IsMember({"sign", "encrypt"}))
        ->capture_default_str();
    init_.add_flag("--mixed-vendors", options_.mixed_vendors,
                   "the farm has Cyclone DDS and Fast DDS participants: protect each submessage "
                   "instead of each RTPS message (docs/security.md, \"Vendors\")");
  }

  bool selected() const override { return init_.parsed(); }

  int run() override {
    options_.protection =
        protection_ == "sign" ? sim::PayloadProtection::kSign : sim::PayloadProtection::kEncrypt;
    const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file_);
    const auto participants = sim::init_security(scenario, options_);
    std::printf("security: %zu participants in %s (%s each %s)\n", participants.size(),
                fs::absolute(options_.dir).string().c_str(), protection_.c_str(),
                options_.mixed_vendors ? "submessage" : "RTPS message");
    std::printf("the CA private keys are in %s: keep them offline\n",
                fs::absolute(options_.dir / "ca-private").string().c_str());
    return 0;
  }

 private:
  CLI::App& init_;
  fs::path scenario_file_;
  sim::SecurityInitOptions options_;
  std::string protection_ = "encrypt";
};

}  // namespace

std::unique_ptr<Command> add_security_command(CLI::App& app) {
  return std::make_unique<SecurityCommand>(app);
}

}  // namespace farm::cli
