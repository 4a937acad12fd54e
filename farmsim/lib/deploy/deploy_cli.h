#pragma once
// The `farmsim deploy compose|k8s SCENARIO --out DIR [options]` command line (CLI11), header
// only so that the farm_sim library does not depend on CLI11; farmsim/commands/deploy_command.cpp
// makes it one of farmsim's commands.
// Errors are core::ConfigError (exit code 2 where main catches them).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "farmsim/lib/deploy/deploy.h"

namespace farm::sim::deploy {

class DeployCli {
 public:
  explicit DeployCli(CLI::App& app) {
    deploy_ = app.add_subcommand(
        "deploy",
        "generate the deployment of a farm scenario, one container per process (plant, one "
        "agent per turbine, farm controller, recorder) with the DDS peers: a compose file or "
        "Kubernetes manifests");
    deploy_->require_subcommand(1);
    compose_ = deploy_->add_subcommand("compose",
                                       "write DIR/compose.yaml (Docker Compose) and DIR/README.md");
    k8s_ = deploy_->add_subcommand(
        "k8s",
        "write DIR/farm.yaml (Kubernetes: ConfigMap, headless Service, StatefulSets, recorder "
        "Job) and DIR/README.md");
    for (auto* sub : {compose_, k8s_}) add_common(sub);
    k8s_->add_option("--namespace", options_.k8s_namespace, "Kubernetes namespace")
        ->capture_default_str();
    k8s_->add_option("--cluster-domain", options_.cluster_domain,
                     "the cluster's DNS domain (the peers' names end in it)")
        ->capture_default_str();
    k8s_->add_option("--results-storage", options_.results_storage,
                     "size of the recorder's PersistentVolumeClaim")
        ->capture_default_str();
    k8s_->add_option("--image-pull-policy", options_.image_pull_policy,
                     "Always | IfNotPresent | Never")
        ->check(CLI::IsMember({"Always", "IfNotPresent", "Never"}))
        ->capture_default_str();
    k8s_->add_flag("--pods", options_.pods,
                   "one Pod per process (peers by pod name) instead of StatefulSets, a Service and "
                   "a Job: what `podman kube play` runs (docs/deployment.md)");
  }
  DeployCli(const DeployCli&) = delete;
  DeployCli& operator=(const DeployCli&) = delete;

  bool parsed() const { return deploy_->parsed(); }
  int run() const {
    return deploy_command(compose_->parsed() ? "compose" : "k8s", scenario_, out_, options_);
  }
  const DeployOptions& options() const { return options_; }

 private:
  void add_common(CLI::App* s) {
    s->add_option("scenario", scenario_, "farm scenario YAML")->required();
    s->add_option("--out", out_, "output folder (created; files of the same names replaced)")
        ->required();
    s->add_flag("--force", options_.force,
                "write into an existing folder farmsim did not create (only its own files)");
    s->add_option("--image", options_.image, "container image (deploy/docker/Dockerfile)")
        ->capture_default_str();
    s->add_option("--dds", options_.vendor, "DDS vendor of every process: cyclone | fast")
        ->check(CLI::IsMember({"cyclone", "fast"}))
        ->capture_default_str();
    for (auto [flag, target] : {std::pair{"--dds-plant", &options_.plant_vendor},
                                {"--dds-agents", &options_.agents_vendor},
                                {"--dds-farm-controller", &options_.farm_controller_vendor},
                                {"--dds-recorder", &options_.recorder_vendor}}) {
      s->add_option_function<std::string>(
           flag, [target = target](const std::string& v) { *target = v; },
           "vendor of this role's processes (overrides --dds): cyclone | fast")
          ->check(CLI::IsMember({"cyclone", "fast"}));
    }
    s->add_option("--domain", options_.domain_id, "DDS domain id")->capture_default_str();
    s->add_option("--run-id", options_.run_id, "run id (default: NAME-<scenario name>)");
    s->add_option("--participants-per-host", options_.participants_per_host,
                  "participant indices probed per peer (one process per container)")
        ->capture_default_str();
    s->add_option("--name", options_.name,
                  "compose project name / prefix of the Kubernetes objects and DNS names")
        ->capture_default_str();
    s->add_option("--configs", options_.configs,
                  "the configs folder mounted in the containers, holding the scenario and every "
                  "file it names (default: the project's configs/ or the scenario's)");
    s->add_option("--start-timeout-s", options_.start_timeout_s,
                  "how long every process waits for the others at the start")
        ->capture_default_str();
    s->add_option("--step-timeout-s", options_.step_timeout_s,
                  "how long a step may wait for its inputs")
        ->capture_default_str();
    s->add_flag("--secure", options_.secure,
                "DDS Security on every process, each with only its own participant's files "
                "(docs/security.md)");
    s->add_option("--security", options_.security,
                  "the folder of `farmsim security init` to deploy (with --secure; default: "
                  "made into OUT/security)");
    s->add_flag("--real-time", options_.real_time,
                "real-time mode on every process: a lost agent or farm controller is survived "
                "(docs/deployment.md)");
  }

  CLI::App* deploy_ = nullptr;
  CLI::App* compose_ = nullptr;
  CLI::App* k8s_ = nullptr;
  std::filesystem::path scenario_, out_;
  DeployOptions options_;
};

}  // namespace farm::sim::deploy
