#pragma once
// Deployment files generated from a farm scenario (`farmsim deploy compose|k8s SCENARIO --out
// DIR`): one container per process of the co-simulation, every one on its own host, discovering
// the others over DDS by unicast to a peers list (--network peers) that is generated with them.
//
//   compose  DIR/compose.yaml: services plant, farm-controller, agent-<id> (one per turbine) and
//            recorder (`farmsim run SCENARIO --transport dds --external ...`, which conducts the
//            run and writes the results folder into DIR/results); the scenario's configs folder
//            is bind-mounted read-only into every container. DIR/.env sets FARM_UID/FARM_GID
//            (the user the recorder writes the results as) to the user who generated it. No
//            top-level `name:`, so Debian 12's docker-compose 1.29 takes it too (-p NAME).
//   k8s      DIR/farm.yaml: a ConfigMap with the scenario; a headless Service whose DNS names are
//            the DDS peers (publishNotReadyAddresses, so a pod is a peer from its start); the
//            StatefulSets <name>-plant and <name>-farm-controller (1 replica each) and
//            <name>-agent (one replica per turbine; ordinal k runs turbine k + 1); a Job
//            <name>-recorder and a PersistentVolumeClaim for its results; resource requests.
//            With --pods: the ConfigMap, the claim and one Pod per process, named
//            <name>-plant, <name>-agent-<id>, <name>-farm-controller, <name>-recorder, which are
//            also the DDS peers: what `podman kube play --network NET` runs.
// Both write DIR/README.md, how to run them. Every file starts with a header naming the scenario
// and the XXH3-64 of its text (the scenario hash every process announces), so a deployment and
// a results folder can be matched. The output depends only on the scenario and the options (no
// date, no host name): generating twice gives the same files.
//
// The image (deploy/docker/Dockerfile) has the entrypoint `farm-role ROLE ARGS...` (plant, agent,
// farm-controller, recorder), the project's configs in /opt/farmsim/configs and runs as the
// non-root user farm (uid 10001). The scenario is mounted at
// /opt/farmsim/configs/<its path in its configs folder>, so the paths in it that are relative
// (../farms/..., ../controllers/...) resolve in the container as on the host.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "farmsim/lib/deploy/yaml_value.h"
#include "scenario/farm_scenario.h"

namespace farm::sim::deploy {

// Where things are inside the image (deploy/docker/Dockerfile).
inline constexpr const char* kImageConfigs = "/opt/farmsim/configs";
inline constexpr const char* kImageResults = "/results";
inline constexpr int kImageUid = 10001;
// Where a secured process finds its security files (the layout of `farmsim security init`, its
// own participant's folder only): compose mounts its secrets there; Kubernetes copies its Secret
// there (an in-memory emptyDir, the key 0600 and owned by the process's uid) before it starts.
inline constexpr const char* kSecurityMount = "/run/farmsim/security";

struct Resources {
  std::string cpu_request;     // e.g. "100m"
  std::string memory_request;  // e.g. "64Mi"
  std::string memory_limit;    // e.g. "256Mi" (no CPU limit: throttling stalls the lock step)
};

struct DeployOptions {
  bool force = false;  // write into an --out folder farmsim did not create (only its own files)
  std::string image = "farmsim:latest";
  std::string image_pull_policy = "IfNotPresent";  // Kubernetes: Always | IfNotPresent | Never
  // DDS vendor of every process (fast | cyclone), and per role (overrides `vendor`).
  std::string vendor = "cyclone";
  std::optional<std::string> plant_vendor, agents_vendor, farm_controller_vendor, recorder_vendor;
  int domain_id = 0;
  std::string run_id;  // default: "<name>-<scenario name>"
  // Participant indices each process probes per peer: each container is a host with one process
  // (index 0), so a few cover it.
  int participants_per_host = 4;
  // The compose project name (`docker compose -p NAME`, in README.md), and the prefix of every
  // Kubernetes object and DNS name.
  std::string name = "farm";
  std::string k8s_namespace = "default";
  std::string cluster_domain = "cluster.local";
  // The configs folder mounted into the containers (compose) and in which the scenario's path
  // is taken; default: the project's configs/ when the scenario is in it, else the parent of the
  // scenario's folder when that folder is called `scenarios`, else the scenario's folder.
  std::filesystem::path configs;
  double start_timeout_s = 600;  // containers start in any order, images may need pulling
  double step_timeout_s = 30;
  bool real_time = false;  // --real-time on every process (the mode that survives a lost pod)
  // Kubernetes: one Pod per process instead of StatefulSets, a Job and a Service, for
  // `podman kube play` (which plays Pods, ConfigMaps and PersistentVolumeClaims, not the others).
  // The peers are the pods' names (podman's DNS on the play's network); the ConfigMap is mounted
  // as a folder (podman has no subPath for ConfigMap volumes) beside the scenario's own folder.
  bool pods = false;
  std::string results_storage = "1Gi";  // Kubernetes: the recorder's PersistentVolumeClaim
  // DDS Security (docs/security.md): every process runs with --secure --security
  // kSecurityMount, holding only its own participant's files. `security`: a folder made by
  // `farmsim security init` for this scenario; empty: made into OUT/security when written (or
  // reused if that folder already holds every participant's files).
  bool secure = false;
  std::filesystem::path security;
};

// One process (container) of the deployment.
struct DeployedProcess {
  std::string role;  // "plant" | "agent" | "farm-controller" | "recorder" (farm-role's roles)
  std::uint16_t turbine_id = 0;
  std::string vendor;
  std::string host;                  // its DNS name: a peer of every process
  std::vector<std::string> command;  // the arguments of the image's entrypoint (farm-role)
  std::string participant;           // its security participant: plant, agent_<id>, ...
};

// What both generators write, worked out once: the processes, their peers and commands.
struct DeployPlan {
  std::string kind;  // "compose" | "k8s"
  std::string scenario_name;
  std::string scenario_hash;                  // XXH3-64 of the scenario text, 16 hex digits
  std::filesystem::path scenario_file;        // absolute, on this host
  std::filesystem::path configs_root;         // absolute, on this host
  std::filesystem::path scenario_in_configs;  // the scenario's path relative to configs_root
  std::string scenario_in_container;          // /opt/farmsim/configs/<scenario_in_configs>
  // Where the ConfigMap is mounted as a folder (DeployOptions::pods), else empty (subPath).
  std::string scenario_mount_dir;
  std::string scenario_text;
  std::size_t turbines = 0;
  std::string run_id;
  std::vector<std::string> peers;          // every process's host name
  std::vector<DeployedProcess> processes;  // recorder, plant, agents by turbine id, farm ctrl
  Resources plant, agent, farm_controller, recorder;
  std::vector<std::string> notes;  // said to the user (e.g. what the image must hold)
  std::string regenerate;          // the farmsim command line that gives these files
  // Secured (DeployOptions::secure): the security folder on this host (absolute; empty until
  // write_deployment when it is to be made into OUT/security).
  bool secure = false;
  bool generate_security = false;
  std::filesystem::path security_dir;
};

// Checks the options and the scenario (it must load, and every file it names must be in the
// configs folder under a relative path) and works out the deployment. kind: compose | k8s.
// Throws core::ConfigError naming the option or the scenario key at fault.
DeployPlan plan_deployment(const std::string& kind, const std::filesystem::path& scenario_file,
                           const DeployOptions& options);

// The files' text (header comment + YAML).
std::string compose_yaml(const DeployPlan& plan, const DeployOptions& options);
std::string kubernetes_yaml(const DeployPlan& plan, const DeployOptions& options);
std::string readme(const DeployPlan& plan, const DeployOptions& options);

// Writes the deployment into `out` (created if needed; files of the same names are replaced,
// nothing else is touched) and returns the files written. A secured plan without a security
// folder gets one: OUT/security, made as `farmsim security init` does (private keys 0600 in
// 0700 folders), or reused when it already holds every participant's valid files.
//
// Secured compose: one secret per participant (its folder: cert_cyclone.pem, cert_fast.pem,
// key.pem, permissions), plus the shared `ca` (the CA certificates) and `governance`, file sources
// ${FARM_SECURITY:-<folder>}/..., each service given only its own, mounted read-only under
// kSecurityMount; the services run as FARM_UID:FARM_GID (.env: the owner of the keys, which
// compose bind-mounts with their host modes). Secured Kubernetes: one Secret per participant
// (<name>-security-<participant>, the seven files, base64 of their bytes); each pod mounts only
// its own (read-only, defaultMode 0440: root-owned, readable through fsGroup 10001) in an init
// container that copies it into an in-memory emptyDir with the key 0600 owned by uid 10001
// (the services refuse a key readable by group), mounted read-only at kSecurityMount. One
// StatefulSet per agent (<name>-agent-<id>, pod <name>-agent-<id>-0) so that each agent pod
// mounts its own Secret.
std::vector<std::filesystem::path> write_deployment(const DeployPlan& plan,
                                                    const DeployOptions& options,
                                                    const std::filesystem::path& out);

// `farmsim deploy KIND SCENARIO --out DIR`: plans, writes, prints what it wrote and the notes.
// Returns 0; throws core::ConfigError for bad options or scenarios (exit code 2 in farmsim).
int deploy_command(const std::string& kind, const std::filesystem::path& scenario,
                   const std::filesystem::path& out, const DeployOptions& options);

}  // namespace farm::sim::deploy
