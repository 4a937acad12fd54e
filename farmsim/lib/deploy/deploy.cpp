#include "farmsim/lib/deploy/deploy.h"

#include <unistd.h>
#include <xxhash.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <regex>
#include <set>

#include "core/config/config_error.h"
#include "core/config/yaml_reader.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/security/security_init.h"
#include "recorder/results/time_series.h"
#include "transport/security/security_options.h"

#ifndef FARM_VERSION
#define FARM_VERSION "unknown"
#endif

namespace farm::sim::deploy {

namespace fs = std::filesystem;
using core::ConfigError;

namespace {

// The deployment has processes of both vendors: a secured one needs a governance for both
// (transport::check_governance_for_mixed_vendors).
bool mixes_vendors(const std::vector<DeployedProcess>& processes) {
  for (const auto& q : processes)
    if (q.vendor != processes.front().vendor) return true;
  return false;
}

// The scenario's key in the ConfigMap: Kubernetes allows only letters, digits, '-', '_' and
// '.' in a key, so a file named with spaces or other letters gets a valid key.
std::string config_map_key(const DeployPlan& p) {
  return safe_path_component(p.scenario_in_configs.filename().string());
}

// The DDS limits of transport/bus.h (kMaxDomainId, kMaxParticipantsPerHost) and the RTPS port
// formula of transport/detail/network.cpp, repeated here so that the generator checks what the
// processes will check when they start, before anything is deployed.
constexpr int kMaxDomainId = 232;
constexpr int kMaxParticipantsPerHost = 120;
constexpr int kRecorderParticipantsPerHost = 32;  // what farmsim run probes (launcher.cpp)
constexpr long kPortBase = 7400, kDomainGain = 250, kUserUnicastOffset = 11;

const char* const kKinds = "compose | k8s";

[[noreturn]] void bad_option(const std::string& option, const std::string& expected) {
  throw ConfigError("command line", option, expected);
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

bool is_dns_label(const std::string& s, std::size_t max_length) {
  static const std::regex label("^[a-z]([-a-z0-9]*[a-z0-9])?$");
  return !s.empty() && s.size() <= max_length && std::regex_match(s, label);
}

// A lowercase DNS label made of `text` (other characters become '-').
std::string dns_safe(const std::string& text) {
  std::string out;
  for (char c : text) {
    const char l = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    const bool ok = (l >= 'a' && l <= 'z') || (l >= '0' && l <= '9');
    if (ok) {
      out += l;
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

bool inside(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

std::string check_vendor(const std::string& v, const std::string& option) {
  if (v != "fast" && v != "cyclone") bad_option(option, "fast or cyclone, got '" + v + "'");
  return v;
}

void validate(const std::string& kind, const DeployOptions& o, std::size_t turbines) {
  if (kind != "compose" && kind != "k8s")
    bad_option("deploy", std::string(kKinds) + ", got '" + kind + "'");
  check_vendor(o.vendor, "--dds");
  const std::pair<const std::optional<std::string>*, const char*> roles[] = {
      {&o.plant_vendor, "--dds-plant"},
      {&o.agents_vendor, "--dds-agents"},
      {&o.farm_controller_vendor, "--dds-farm-controller"},
      {&o.recorder_vendor, "--dds-recorder"}};
  for (const auto& [v, option] : roles)
    if (*v) check_vendor(**v, option);
  if (o.domain_id < 0 || o.domain_id > kMaxDomainId)
    bad_option("--domain", "a DDS domain id in 0.." + std::to_string(kMaxDomainId));
  if (o.participants_per_host < 1 || o.participants_per_host > kMaxParticipantsPerHost)
    bad_option("--participants-per-host", "1.." + std::to_string(kMaxParticipantsPerHost));
  const long probed = std::max(o.participants_per_host, kRecorderParticipantsPerHost);
  const long highest =
      kPortBase + kDomainGain * o.domain_id + kUserUnicastOffset + 2 * (probed - 1);
  if (highest > 65535)
    bad_option("--domain", "a lower domain id: domain " + std::to_string(o.domain_id) + " with " +
                               std::to_string(probed) + " participant indices needs UDP port " +
                               std::to_string(highest));
  if (!is_dns_label(o.name, 30))
    bad_option("--name", "a lowercase DNS label of at most 30 characters (a-z, 0-9, '-'), got '" +
                             o.name + "'");
  if (!is_dns_label(o.k8s_namespace, 63))
    bad_option("--namespace", "a Kubernetes namespace name, got '" + o.k8s_namespace + "'");
  static const std::regex domain("^[a-z0-9]([-a-z0-9.]*[a-z0-9])?$");
  if (!std::regex_match(o.cluster_domain, domain))
    bad_option("--cluster-domain",
               "a DNS domain such as cluster.local, got '" + o.cluster_domain + "'");
  static const std::regex image("^[^\\s]+$");
  if (!std::regex_match(o.image, image))
    bad_option("--image", "an image reference without spaces, got '" + o.image + "'");
  if (o.image_pull_policy != "Always" && o.image_pull_policy != "IfNotPresent" &&
      o.image_pull_policy != "Never")
    bad_option("--image-pull-policy", "Always, IfNotPresent or Never");
  static const std::regex run_id("^[A-Za-z0-9][-A-Za-z0-9_.]{0,63}$");
  if (!o.run_id.empty() && !std::regex_match(o.run_id, run_id))
    bad_option("--run-id",
               "1 to 64 characters of A-Z a-z 0-9 - _ . (no spaces), got '" + o.run_id + "'");
  if (!(o.start_timeout_s > 0) || !std::isfinite(o.start_timeout_s))
    bad_option("--start-timeout-s", "a positive number of seconds");
  if (!(o.step_timeout_s > 0) || !std::isfinite(o.step_timeout_s))
    bad_option("--step-timeout-s", "a positive number of seconds");
  static const std::regex quantity("^[0-9]+(\\.[0-9]+)?(Ki|Mi|Gi|Ti|Pi|Ei|k|M|G|T|P|E)?$");
  if (!std::regex_match(o.results_storage, quantity))
    bad_option("--results-storage",
               "a Kubernetes quantity such as 1Gi, got '" + o.results_storage + "'");
  // farmsim run (the recorder) accepts at most this many participants in one run.
  if (turbines + 3 > static_cast<std::size_t>(kMaxParticipantsPerHost))
    bad_option("scenario", "a farm of at most " + std::to_string(kMaxParticipantsPerHost - 3) +
                               " turbines for one run, got " + std::to_string(turbines));
}

// Every file a YAML file names (a string value that is an existing path, relative to the file's
// folder or absolute), followed into the YAML files it names: all must be inside `root` under a
// relative path, or the containers, which see `root` only, would not find them.
void check_references(const fs::path& file, const fs::path& root, std::set<fs::path>& visited) {
  const fs::path canonical = fs::weakly_canonical(file);
  if (!visited.insert(canonical).second) return;
  const YAML::Node top = core::load_yaml_file(file);
  const fs::path dir = file.parent_path();
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& key) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        walk(kv.second, key.empty() ? k : key + "." + k);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) walk(n[i], key + "[" + std::to_string(i) + "]");
    } else if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s.empty() || s == "." || s.size() > 4096 || s.find('\n') != std::string::npos) return;
      const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : dir / s;
      std::error_code ec;
      if (!fs::exists(p, ec)) return;
      if (fs::path(s).is_absolute()) {
        throw ConfigError(file.string(), key,
                          "a path relative to this file's folder: the absolute path " + s +
                              " does not exist in the containers, which see only the configs "
                              "folder " +
                              root.string() + " (as " + kImageConfigs + ")");
      }
      const fs::path target = fs::weakly_canonical(p);
      if (!inside(target, root) && target != root) {
        throw ConfigError(file.string(), key,
                          "a file inside the configs folder " + root.string() +
                              " (the only one the containers see, as " + kImageConfigs + "): '" +
                              s + "' is " + target.string() +
                              ", outside it; move it there, or give the folder that holds all "
                              "of the scenario's files with --configs");
      }
      const auto ext = target.extension();
      if (fs::is_regular_file(target) && (ext == ".yaml" || ext == ".yml"))
        check_references(target, root, visited);
    }
  };
  walk(top, "");
}

fs::path default_configs_root(const fs::path& scenario) {
  std::error_code ec;
  const fs::path project = fs::weakly_canonical(data_path("configs"), ec);
  if (!ec && fs::is_directory(project) && inside(scenario, project)) return project;
  const fs::path folder = scenario.parent_path();
  if (folder.filename() == "scenarios") return folder.parent_path();
  return folder;
}

std::string vendor_of(const DeployOptions& o, const std::optional<std::string>& role) {
  return role ? *role : o.vendor;
}

std::string command_line(const std::string& kind, const fs::path& scenario,
                         const DeployOptions& o) {
  const DeployOptions d;
  std::vector<std::string> a = {"farmsim", "deploy", kind, scenario.string(), "--out", "DIR"};
  auto opt = [&](const char* name, const std::string& v, const std::string& def) {
    if (v != def) {
      a.push_back(name);
      a.push_back(v);
    }
  };
  opt("--image", o.image, d.image);
  opt("--image-pull-policy", o.image_pull_policy, d.image_pull_policy);
  opt("--dds", o.vendor, d.vendor);
  opt("--dds-plant", o.plant_vendor.value_or(""), "");
  opt("--dds-agents", o.agents_vendor.value_or(""), "");
  opt("--dds-farm-controller", o.farm_controller_vendor.value_or(""), "");
  opt("--dds-recorder", o.recorder_vendor.value_or(""), "");
  opt("--domain", std::to_string(o.domain_id), std::to_string(d.domain_id));
  opt("--run-id", o.run_id, d.run_id);
  opt("--participants-per-host", std::to_string(o.participants_per_host),
      std::to_string(d.participants_per_host));
  opt("--name", o.name, d.name);
  if (kind == "k8s") {
    opt("--namespace", o.k8s_namespace, d.k8s_namespace);
    opt("--cluster-domain", o.cluster_domain, d.cluster_domain);
    opt("--results-storage", o.results_storage, d.results_storage);
    if (o.pods) a.push_back("--pods");
  }
  opt("--configs", o.configs.string(), d.configs.string());
  opt("--start-timeout-s", number_text(o.start_timeout_s), number_text(d.start_timeout_s));
  opt("--step-timeout-s", number_text(o.step_timeout_s), number_text(d.step_timeout_s));
  if (o.real_time) a.push_back("--real-time");
  if (o.secure) a.push_back("--secure");
  opt("--security", o.security.string(), "");
  return join(a, " ");
}

// The files of one participant in a `farmsim security init` folder: where each is in that folder
// (and in kSecurityMount), and the key it has in the participant's Kubernetes Secret.
struct SecurityFile {
  std::string path;        // relative to the folder
  std::string secret_key;  // its key in the Secret (letters, digits, '-', '_', '.')
};

std::vector<SecurityFile> security_files_of(const std::string& participant) {
  return {{"ca/identity_ca.pem", "identity_ca.pem"},
          {"ca/permissions_ca.pem", "permissions_ca.pem"},
          {"governance.p7s", "governance.p7s"},
          {participant + "/cert_cyclone.pem", "cert_cyclone.pem"},
          {participant + "/cert_fast.pem", "cert_fast.pem"},
          {participant + "/key.pem", "key.pem"},
          {participant + "/permissions.p7s", "permissions.p7s"}};
}

std::string file_bytes(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw ConfigError(file.string(), "security", "a readable file of the security folder");
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 0x3f] : '=';
  }
  return out;
}

// The Kubernetes Secret of a participant: <name>-security-<participant as a DNS label>.
std::string secret_name(const DeployOptions& o, const std::string& participant) {
  return o.name + "-security-" + dns_safe(participant);
}

void require_security_dir(const DeployPlan& p) {
  if (p.secure && p.security_dir.empty())
    throw std::logic_error("a secured deployment plan without its security folder");
}

std::string mebibytes(double bytes) {
  return std::to_string(static_cast<long long>(std::ceil(bytes / (1024.0 * 1024.0)))) + "Mi";
}

// Requests from what the processes were measured to use (tests/multihost: about 25 MiB each for
// 3 turbines; 45 MiB for a whole 9-turbine 1200 s turbulent run in one process), with margin;
// the plant's and the recorder's memory grow with the farm and (recorder) the recorded rows.
void size_resources(DeployPlan& p, const FarmScenario& s) {
  const double n = static_cast<double>(p.turbines);
  const double rows = static_cast<double>(s.steps / std::max(1, s.output_every) + 1);
  const double series_bytes = (27.0 * n + 7.0) * rows * 8.0;  // channels per turbine, farm
  const double mib = 1024.0 * 1024.0;
  const double plant = 64 * mib + 2 * mib * n;
  const double recorder = 64 * mib + 2 * series_bytes;
  p.plant = {std::to_string(250 + static_cast<long>(25 * n)) + "m", mebibytes(plant),
             mebibytes(std::max(256 * mib, 4 * plant))};
  p.agent = {"100m", "64Mi", "256Mi"};
  p.farm_controller = {"100m", "64Mi", "256Mi"};
  p.recorder = {"200m", mebibytes(recorder), mebibytes(std::max(256 * mib, 4 * recorder))};
}

std::string header(const DeployPlan& p, const std::string& what) {
  std::string h;
  h += "# " + what + ", generated by `farmsim deploy " + p.kind + "` (farmsim " + FARM_VERSION +
       ")\n";
  h += "# from the farm scenario '" + p.scenario_name + "': " + p.scenario_in_configs.string() +
       " in " + p.configs_root.string() + "\n";
  h += "#   scenario xxh3_64 " + p.scenario_hash +
       " (the scenario hash every process announces), " + std::to_string(p.turbines) +
       " turbines, run id " + p.run_id + "\n";
  h += "# Do not edit; regenerate with:\n#   " + p.regenerate + "\n";
  h += "# How to run it: README.md beside this file (and docs/deployment.md).\n";
  return h;
}

YamlValue env_list(const std::vector<std::pair<std::string, std::string>>& vars) {
  YamlValue list = YamlValue::sequence();
  for (const auto& [k, v] : vars) {
    YamlValue e;
    e["name"] = k;
    e["value"] = v;
    list.push_back(e);
  }
  return list;
}

std::vector<std::pair<std::string, std::string>> dds_env(const DeployPlan& p,
                                                         const DeployedProcess& proc,
                                                         const DeployOptions& o) {
  return {{"FARM_DDS_VENDOR", proc.vendor},
          {"FARM_DDS_DOMAIN", std::to_string(o.domain_id)},
          {"FARM_RUN_ID", p.run_id}};
}

}  // namespace

DeployPlan plan_deployment(const std::string& kind, const fs::path& scenario_file,
                           const DeployOptions& o) {
  if (kind != "compose" && kind != "k8s")
    bad_option("deploy", std::string(kKinds) + ", got '" + kind + "'");
  const FarmScenario s = load_farm_scenario(scenario_file);
  DeployPlan p;
  p.kind = kind;
  p.scenario_name = s.name;
  p.scenario_text = s.text;
  p.scenario_hash = hex64(XXH3_64bits(s.text.data(), s.text.size()));
  p.turbines = s.farm.turbines.size();
  validate(kind, o, p.turbines);
  for (std::size_t i = 0; i < s.farm.turbines.size(); ++i)
    if (s.farm.turbines[i].id != static_cast<int>(i) + 1)
      throw ConfigError(scenario_file.string(), "farm",
                        "turbines numbered 1..N in file order (the StatefulSet ordinal is the "
                        "turbine id - 1)");

  p.scenario_file = fs::weakly_canonical(fs::absolute(scenario_file));
  p.configs_root = o.configs.empty() ? default_configs_root(p.scenario_file)
                                     : fs::weakly_canonical(fs::absolute(o.configs));
  if (!fs::is_directory(p.configs_root))
    bad_option("--configs", "an existing folder, got " + p.configs_root.string());
  if (!inside(p.scenario_file, p.configs_root))
    bad_option("--configs", "the folder that holds the scenario " + p.scenario_file.string() +
                                " (and every file it names), got " + p.configs_root.string());
  p.scenario_in_configs = p.scenario_file.lexically_relative(p.configs_root);
  p.scenario_in_container = std::string(kImageConfigs) + "/" + p.scenario_in_configs.string();
  const bool pods = kind == "k8s" && o.pods;
  if (pods) {
    // The ConfigMap as a folder at the depth of the scenario's own folder, so that its relative
    // paths (../farms/...) resolve as they do beside it.
    const fs::path folder = p.scenario_in_configs.parent_path();
    if (folder.empty())
      bad_option("--pods",
                 "a scenario in a subfolder of the configs folder (its relative paths "
                 "resolve from the ConfigMap's folder beside it), got " +
                     p.scenario_in_configs.string() + " in " + p.configs_root.string());
    p.scenario_mount_dir =
        std::string(kImageConfigs) + "/" + (folder.parent_path() / (o.name + "-scenario")).string();
    p.scenario_in_container = p.scenario_mount_dir + "/" + config_map_key(p);
  }
  std::set<fs::path> visited;
  check_references(p.scenario_file, p.configs_root, visited);

  const std::string default_run = dns_safe(o.name + "-" + s.name).substr(0, 64);
  p.run_id = o.run_id.empty() ? default_run : o.run_id;
  p.regenerate = command_line(kind, scenario_file, o);
  size_resources(p, s);

  // Host names: compose service names, or the pods' names under the headless Service.
  const bool k8s = kind == "k8s";
  const std::string domain = "." + o.name + "-dds." + o.k8s_namespace + ".svc." + o.cluster_domain;
  auto host = [&](const std::string& compose_name, const std::string& pod) {
    if (pods) return o.name + "-" + compose_name;
    return k8s ? o.name + "-" + pod + domain : compose_name;
  };
  if (!o.security.empty() && !o.secure)
    bad_option("--security", "--secure with it (the folder of a secured deployment)");
  // Secured on Kubernetes: one StatefulSet per agent (pod <name>-agent-<id>-0), so that each
  // agent pod mounts its own Secret (a StatefulSet's pods share one template).
  const bool agent_sets = k8s && !pods && o.secure;
  std::vector<DeployedProcess> procs;
  procs.push_back(
      {"recorder", 0, vendor_of(o, o.recorder_vendor), host("recorder", "recorder"), {}, {}});
  procs.push_back({"plant", 0, vendor_of(o, o.plant_vendor), host("plant", "plant-0"), {}, {}});
  for (std::size_t i = 0; i < p.turbines; ++i) {
    const auto id = static_cast<std::uint16_t>(i + 1);
    procs.push_back(
        {"agent",
         id,
         vendor_of(o, o.agents_vendor),
         host("agent-" + std::to_string(id),
              agent_sets ? "agent-" + std::to_string(id) + "-0" : "agent-" + std::to_string(i)),
         {},
         {}});
  }
  procs.push_back({"farm-controller",
                   0,
                   vendor_of(o, o.farm_controller_vendor),
                   host("farm-controller", "farm-controller-0"),
                   {},
                   {}});
  for (const auto& q : procs) p.peers.push_back(q.host);
  const std::string peers = join(p.peers, ",");

  std::vector<std::string> service_args = {"--scenario",
                                           p.scenario_in_container,
                                           "--network",
                                           "peers",
                                           "--peers",
                                           peers,
                                           "--participants-per-host",
                                           std::to_string(o.participants_per_host),
                                           "--start-timeout-s",
                                           number_text(o.start_timeout_s),
                                           "--step-timeout-s",
                                           number_text(o.step_timeout_s)};
  if (o.real_time) service_args.push_back("--real-time");
  for (auto& q : procs) {
    if (q.role == "recorder") {
      q.command = {"recorder",
                   p.scenario_in_container,
                   "--transport",
                   "dds",
                   "--external",
                   "plant,farm_controller,agents",
                   "--dds",
                   q.vendor,
                   "--domain",
                   std::to_string(o.domain_id),
                   "--run-id",
                   p.run_id,
                   "--network",
                   "peers",
                   "--peers",
                   peers,
                   "--out",
                   std::string(kImageResults) + "/" + p.run_id,
                   "--no-plots",
                   "--start-timeout-s",
                   number_text(o.start_timeout_s),
                   "--step-timeout-s",
                   number_text(o.step_timeout_s)};
      if (o.real_time) q.command.push_back("--real-time");
      continue;
    }
    q.command = {q.role};
    if (q.role == "agent") {
      if (k8s && !pods && !agent_sets) {
        q.command.push_back("--turbine-id-from-ordinal");
      } else {
        q.command.push_back("--turbine-id");
        q.command.push_back(std::to_string(q.turbine_id));
      }
    }
    q.command.insert(q.command.end(), service_args.begin(), service_args.end());
  }
  for (auto& q : procs) {
    q.participant = q.role == "agent"             ? "agent_" + std::to_string(q.turbine_id)
                    : q.role == "farm-controller" ? std::string("farm_controller")
                                                  : q.role;
  }
  if (o.secure) {
    p.secure = true;
    if (o.security.empty()) {
      p.generate_security = true;
    } else {
      p.security_dir = fs::weakly_canonical(fs::absolute(o.security));
      if (!fs::is_directory(p.security_dir))
        bad_option("--security",
                   "a folder made by `farmsim security init` for this scenario, got " +
                       p.security_dir.string());
      for (const auto& q : procs)
        transport::check_security_files(transport::security_files(p.security_dir, q.participant));
      if (mixes_vendors(procs))
        transport::check_governance_for_mixed_vendors(
            transport::security_files(p.security_dir, "recorder").governance);
    }
    for (auto& q : procs) {
      q.command.push_back("--secure");
      q.command.push_back("--security");
      q.command.push_back(kSecurityMount);
    }
  }
  p.processes = std::move(procs);

  const fs::path project = fs::weakly_canonical(data_path("configs"));
  if (k8s && p.configs_root != project) {
    p.notes.push_back(
        "the pods read the files the scenario names from the image's " +
        std::string(kImageConfigs) +
        " (the project's configs/ when the image was built; only "
        "the scenario itself comes from the ConfigMap): " +
        p.configs_root.string() +
        " is not the project's configs folder, so put its files into configs/ before building "
        "the image");
  }
  return p;
}

std::string compose_yaml(const DeployPlan& p, const DeployOptions& o) {
  // No top-level `name:` (Compose v2 only): the project name is given with -p (README.md), so
  // the file also works with Debian 12's docker-compose 1.29.
  YamlValue doc;
  YamlValue& meta = doc["x-farmsim"];
  meta["project"] = o.name;
  meta["scenario"] = p.scenario_name;
  meta["scenario_file"] = p.scenario_in_configs.string();
  meta["scenario_xxh3_64"] = p.scenario_hash;
  meta["turbines"] = YamlValue::integer(static_cast<long long>(p.turbines));
  meta["run_id"] = p.run_id;
  meta["peers"] = join(p.peers, ",");
  YamlValue& services = doc["services"];
  const std::string configs =
      "${FARM_CONFIGS:-" + p.configs_root.string() + "}";  // overridable on another host
  for (const auto& q : p.processes) {
    const std::string name = q.role == "agent" ? "agent-" + std::to_string(q.turbine_id) : q.role;
    YamlValue& s = services[name];
    s["image"] = o.image;
    s["hostname"] = q.host;
    s["command"] = YamlValue::sequence(q.command);
    YamlValue& env = s["environment"];
    for (const auto& [k, v] : dds_env(p, q, o)) env[k] = v;
    if (q.role == "recorder" || p.secure) {
      // The results folder is written by the user who runs compose (FARM_UID/FARM_GID), so it
      // is theirs on the host. Secured, every service runs as that user: compose bind-mounts a
      // file secret with its host owner and mode, and the key is its owner's only (0600).
      s["user"] = "${FARM_UID:-" + std::to_string(kImageUid) + "}:${FARM_GID:-" +
                  std::to_string(kImageUid) + "}";
    }
    if (p.secure) {
      // Its own participant's folder and the shared CA certificates and governance, nothing
      // of another participant's.
      YamlValue& secrets = s["secrets"];
      for (const auto& [source, target] : {std::pair<std::string, std::string>{"ca", "ca"},
                                           {"governance", "governance.p7s"},
                                           {q.participant, q.participant}}) {
        YamlValue e;
        e["source"] = source;
        e["target"] = std::string(kSecurityMount) + "/" + target;
        secrets.push_back(e);
      }
    }
    YamlValue& volumes = s["volumes"];
    YamlValue cfg;
    cfg["type"] = "bind";
    cfg["source"] = configs;
    cfg["target"] = kImageConfigs;
    cfg["read_only"] = YamlValue::boolean(true);
    volumes.push_back(cfg);
    if (q.role == "recorder") {
      YamlValue res;
      res["type"] = "bind";
      res["source"] = "${FARM_RESULTS:-./results}";
      res["target"] = kImageResults;
      volumes.push_back(res);
    }
    s["read_only"] = YamlValue::boolean(true);
    s["tmpfs"] = YamlValue::sequence({"/tmp"});
    s["cap_drop"] = YamlValue::sequence({"ALL"});
    s["security_opt"] = YamlValue::sequence({"no-new-privileges:true"});
    s["networks"] = YamlValue::sequence({"farm"});
    s["restart"] = "no";
    s["stop_grace_period"] = "30s";
  }
  YamlValue& net = doc["networks"]["farm"];
  net["driver"] = "bridge";
  if (p.secure) {
    require_security_dir(p);
    // File sources, overridable on another host (FARM_SECURITY) like the configs.
    const std::string dir = "${FARM_SECURITY:-" + p.security_dir.string() + "}";
    YamlValue& secrets = doc["secrets"];
    secrets["ca"]["file"] = dir + "/ca";
    secrets["governance"]["file"] = dir + "/governance.p7s";
    for (const auto& q : p.processes) secrets[q.participant]["file"] = dir + "/" + q.participant;
  }
  return header(p, "Docker Compose file of a farm co-simulation") + emit_yaml(doc);
}

namespace {

YamlValue labels(const DeployOptions& o, const std::string& component) {
  YamlValue l;
  l["app.kubernetes.io/name"] = o.name + "-" + component;
  l["app.kubernetes.io/component"] = component;
  l["app.kubernetes.io/part-of"] = o.name;
  l["app.kubernetes.io/managed-by"] = "farmsim-deploy";
  return l;
}

YamlValue metadata(const DeployPlan& p, const DeployOptions& o, const std::string& name,
                   const std::string& component) {
  YamlValue m;
  m["name"] = name;
  m["namespace"] = o.k8s_namespace;
  m["labels"] = labels(o, component);
  YamlValue& a = m["annotations"];
  a["farmsim/scenario"] = p.scenario_name;
  a["farmsim/scenario-xxh3-64"] = p.scenario_hash;
  a["farmsim/run-id"] = p.run_id;
  return m;
}

YamlValue resources(const Resources& r) {
  YamlValue v;
  v["requests"]["cpu"] = r.cpu_request;
  v["requests"]["memory"] = r.memory_request;
  v["limits"]["memory"] = r.memory_limit;
  return v;
}

// The pod template of one role: the image's entrypoint with the process's command as args, the
// scenario from the ConfigMap at its place in the image's configs, non-root, read-only root.
YamlValue pod_spec(const DeployPlan& p, const DeployOptions& o, const DeployedProcess& q,
                   const Resources& r, bool results, bool idle_after_run) {
  YamlValue spec;
  YamlValue& sc = spec["securityContext"];
  sc["runAsNonRoot"] = YamlValue::boolean(true);
  sc["runAsUser"] = YamlValue::integer(kImageUid);
  sc["runAsGroup"] = YamlValue::integer(kImageUid);
  sc["fsGroup"] = YamlValue::integer(kImageUid);
  sc["seccompProfile"]["type"] = "RuntimeDefault";
  spec["terminationGracePeriodSeconds"] = 30;
  spec["enableServiceLinks"] = YamlValue::boolean(false);
  YamlValue& c = spec["containers"].push_back(YamlValue::map());
  c["name"] = q.role;
  c["image"] = o.image;
  c["imagePullPolicy"] = o.image_pull_policy;
  c["args"] = YamlValue::sequence(q.command);
  auto vars = dds_env(p, q, o);
  // A StatefulSet restarts a container that ends: the service, once its run ended, stays idle
  // (farm-role) instead of waiting for a run that will not come again.
  if (idle_after_run) vars.emplace_back("FARM_AFTER_RUN", "idle");
  c["env"] = env_list(vars);
  c["resources"] = resources(r);
  YamlValue& csc = c["securityContext"];
  csc["allowPrivilegeEscalation"] = YamlValue::boolean(false);
  csc["readOnlyRootFilesystem"] = YamlValue::boolean(true);
  csc["capabilities"]["drop"] = YamlValue::sequence({"ALL"});
  YamlValue& mounts = c["volumeMounts"];
  YamlValue scenario;
  scenario["name"] = "scenario";
  if (p.scenario_mount_dir.empty()) {
    scenario["mountPath"] = p.scenario_in_container;
    scenario["subPath"] = config_map_key(p);
  } else {
    scenario["mountPath"] = p.scenario_mount_dir;
  }
  scenario["readOnly"] = YamlValue::boolean(true);
  mounts.push_back(scenario);
  YamlValue tmp;
  tmp["name"] = "tmp";
  tmp["mountPath"] = "/tmp";
  mounts.push_back(tmp);
  if (results) {
    YamlValue m;
    m["name"] = "results";
    m["mountPath"] = kImageResults;
    mounts.push_back(m);
  }
  // Ready once its DDS participant exists (or its run completed): farm-healthcheck, the image's
  // HEALTHCHECK. No liveness probe: a restarted process cannot rejoin a lock-step run.
  YamlValue& probe = c["readinessProbe"];
  probe["exec"]["command"] = YamlValue::sequence({"farm-healthcheck"});
  probe["initialDelaySeconds"] = 5;
  probe["periodSeconds"] = 10;
  probe["failureThreshold"] = 3;
  YamlValue& volumes = spec["volumes"];
  YamlValue cm;
  cm["name"] = "scenario";
  cm["configMap"]["name"] = o.name + "-scenario";
  volumes.push_back(cm);
  YamlValue tv;
  tv["name"] = "tmp";
  tv["emptyDir"] = YamlValue::map();
  volumes.push_back(tv);
  if (results) {
    YamlValue rv;
    rv["name"] = "results";
    rv["persistentVolumeClaim"]["claimName"] = o.name + "-results";
    volumes.push_back(rv);
  }
  if (p.secure) {
    // Its own Secret only. Secret files are root's; with fsGroup 10001 they are readable by
    // the group (0440), which the services refuse for a private key: an init container copies
    // them into an in-memory emptyDir, owned by uid 10001, the key 0600, mounted read-only.
    const std::string secret_mount = "/run/farmsim/secret";
    YamlValue security;
    security["name"] = "security";
    security["mountPath"] = kSecurityMount;
    security["readOnly"] = YamlValue::boolean(true);
    c["volumeMounts"].push_back(security);  // `mounts` moved when c got its probe
    std::string copy = "umask 077; mkdir -p " + std::string(kSecurityMount) + "/ca " +
                       kSecurityMount + "/" + q.participant + "; for f in";
    for (const auto& f : security_files_of(q.participant)) copy += " " + f.path;
    copy += "; do cat \"" + secret_mount + "/$f\" > \"" + kSecurityMount + "/$f\"; done";
    YamlValue init;  // added to spec last: adding a key to spec moves its values
    init["name"] = "security-files";
    init["image"] = o.image;
    init["imagePullPolicy"] = o.image_pull_policy;
    init["command"] = YamlValue::sequence({"/bin/sh", "-ec", copy});
    init["resources"] = resources({"10m", "16Mi", "64Mi"});
    YamlValue& isc = init["securityContext"];
    isc["allowPrivilegeEscalation"] = YamlValue::boolean(false);
    isc["readOnlyRootFilesystem"] = YamlValue::boolean(true);
    isc["capabilities"]["drop"] = YamlValue::sequence({"ALL"});
    YamlValue sm;
    sm["name"] = "security-secret";
    sm["mountPath"] = secret_mount;
    sm["readOnly"] = YamlValue::boolean(true);
    init["volumeMounts"].push_back(sm);
    YamlValue dm;
    dm["name"] = "security";
    dm["mountPath"] = kSecurityMount;
    init["volumeMounts"].push_back(dm);
    YamlValue sv;
    sv["name"] = "security-secret";
    sv["secret"]["secretName"] = secret_name(o, q.participant);
    sv["secret"]["defaultMode"] = YamlValue::integer(0440);
    YamlValue& items = sv["secret"]["items"];
    for (const auto& f : security_files_of(q.participant)) {
      YamlValue item;
      item["key"] = f.secret_key;
      item["path"] = f.path;
      items.push_back(item);
    }
    volumes.push_back(sv);
    YamlValue ev;
    ev["name"] = "security";
    ev["emptyDir"]["medium"] = "Memory";
    ev["emptyDir"]["sizeLimit"] = "1Mi";
    volumes.push_back(ev);
    spec["initContainers"].push_back(init);
  }
  return spec;
}

YamlValue stateful_set(const DeployPlan& p, const DeployOptions& o, const std::string& component,
                       const DeployedProcess& q, const Resources& r, std::size_t replicas) {
  YamlValue d;
  d["apiVersion"] = "apps/v1";
  d["kind"] = "StatefulSet";
  d["metadata"] = metadata(p, o, o.name + "-" + component, component);
  YamlValue& spec = d["spec"];
  spec["serviceName"] = o.name + "-dds";
  spec["replicas"] = YamlValue::integer(static_cast<long long>(replicas));
  // Every pod at once: a run starts when all of them have joined, none waits for another.
  spec["podManagementPolicy"] = "Parallel";
  spec["selector"]["matchLabels"]["app.kubernetes.io/name"] = o.name + "-" + component;
  YamlValue& tpl = spec["template"];
  tpl["metadata"]["labels"] = labels(o, component);
  tpl["metadata"]["annotations"]["farmsim/scenario-xxh3-64"] = p.scenario_hash;
  tpl["spec"] = pod_spec(p, o, q, r, false, true);
  return d;
}

const DeployedProcess& process(const DeployPlan& p, const std::string& role) {
  for (const auto& q : p.processes)
    if (q.role == role) return q;
  throw std::logic_error("deploy plan without a " + role);
}

}  // namespace

std::string kubernetes_yaml(const DeployPlan& p, const DeployOptions& o) {
  std::vector<YamlValue> docs;
  {
    YamlValue cm;
    cm["apiVersion"] = "v1";
    cm["kind"] = "ConfigMap";
    cm["metadata"] = metadata(p, o, o.name + "-scenario", "scenario");
    cm["data"][config_map_key(p)] = YamlValue::literal(p.scenario_text);
    docs.push_back(cm);
  }
  if (p.secure) {
    // One Secret per participant: the CA certificates, the governance and its own identity and
    // permissions, byte for byte (base64). Key material is never in a ConfigMap.
    require_security_dir(p);
    for (const auto& q : p.processes) {
      YamlValue secret;
      secret["apiVersion"] = "v1";
      secret["kind"] = "Secret";
      secret["metadata"] = metadata(p, o, secret_name(o, q.participant), "security");
      secret["metadata"]["labels"]["farmsim/participant"] = dns_safe(q.participant);
      secret["type"] = "Opaque";
      for (const auto& f : security_files_of(q.participant))
        secret["data"][f.secret_key] = base64(file_bytes(p.security_dir / f.path));
      docs.push_back(secret);
    }
  }
  if (!o.pods) {
    // The DDS peers: every pod's DNS name <pod>.<name>-dds.<namespace>.svc.<cluster domain>,
    // there from the pod's start (publishNotReadyAddresses), as the processes resolve their
    // peers when they start. The ports are the RTPS unicast ports of the participant indices
    // the processes use (discovery 7410 + 250 d + 2 i, user data one above).
    YamlValue svc;
    svc["apiVersion"] = "v1";
    svc["kind"] = "Service";
    svc["metadata"] = metadata(p, o, o.name + "-dds", "dds");
    YamlValue& spec = svc["spec"];
    spec["clusterIP"] = "None";
    spec["publishNotReadyAddresses"] = YamlValue::boolean(true);
    spec["selector"]["app.kubernetes.io/part-of"] = o.name;
    YamlValue& ports = spec["ports"];
    for (int i = 0; i < o.participants_per_host; ++i) {
      const long base = kPortBase + kDomainGain * o.domain_id + 10 + 2 * i;
      for (int k = 0; k < 2; ++k) {
        YamlValue port;
        port["name"] = std::string(k == 0 ? "spdp-" : "data-") + std::to_string(i);
        port["protocol"] = "UDP";
        port["port"] = YamlValue::integer(base + k);
        port["targetPort"] = YamlValue::integer(base + k);
        ports.push_back(port);
      }
    }
    docs.push_back(svc);
  }
  {
    YamlValue pvc;
    pvc["apiVersion"] = "v1";
    pvc["kind"] = "PersistentVolumeClaim";
    pvc["metadata"] = metadata(p, o, o.name + "-results", "results");
    pvc["spec"]["accessModes"] = YamlValue::sequence({"ReadWriteOnce"});
    pvc["spec"]["resources"]["requests"]["storage"] = o.results_storage;
    docs.push_back(pvc);
  }
  if (o.pods) {
    // One Pod per process, its name its DNS name (the peers); nothing restarts them.
    for (const auto& q : p.processes) {
      const Resources& r = q.role == "plant"             ? p.plant
                           : q.role == "agent"           ? p.agent
                           : q.role == "farm-controller" ? p.farm_controller
                                                         : p.recorder;
      YamlValue pod;
      pod["apiVersion"] = "v1";
      pod["kind"] = "Pod";
      pod["metadata"] = metadata(p, o, q.host, q.role);
      if (q.role == "agent")
        pod["metadata"]["labels"]["farmsim/turbine"] = std::to_string(q.turbine_id);
      YamlValue spec = pod_spec(p, o, q, r, q.role == "recorder", false);
      YamlValue full;
      full["hostname"] = q.host;
      full["restartPolicy"] = "Never";
      for (std::size_t i = 0; i < spec.keys().size(); ++i) full[spec.keys()[i]] = spec.items()[i];
      pod["spec"] = full;
      docs.push_back(pod);
    }
    return header(p, "Kubernetes Pods of a farm co-simulation (podman kube play)") +
           emit_yaml_documents(docs);
  }
  docs.push_back(stateful_set(p, o, "plant", process(p, "plant"), p.plant, 1));
  docs.push_back(
      stateful_set(p, o, "farm-controller", process(p, "farm-controller"), p.farm_controller, 1));
  if (p.secure) {
    for (const auto& q : p.processes) {
      if (q.role != "agent") continue;
      YamlValue agent = stateful_set(p, o, "agent-" + std::to_string(q.turbine_id), q, p.agent, 1);
      docs.push_back(agent);
    }
  } else {
    YamlValue agents = stateful_set(p, o, "agent", process(p, "agent"), p.agent, p.turbines);
    docs.push_back(agents);
  }
  {
    YamlValue job;
    job["apiVersion"] = "batch/v1";
    job["kind"] = "Job";
    job["metadata"] = metadata(p, o, o.name + "-recorder", "recorder");
    YamlValue& spec = job["spec"];
    spec["backoffLimit"] = 0;  // a failed run is a result (its folder says why), not a retry
    YamlValue& tpl = spec["template"];
    tpl["metadata"]["labels"] = labels(o, "recorder");
    YamlValue pod = pod_spec(p, o, process(p, "recorder"), p.recorder, true, false);
    YamlValue full;
    // The Job's pod gets its DNS name under the headless Service from hostname + subdomain.
    full["hostname"] = o.name + "-recorder";
    full["subdomain"] = o.name + "-dds";
    full["restartPolicy"] = "Never";
    for (std::size_t i = 0; i < pod.keys().size(); ++i) full[pod.keys()[i]] = pod.items()[i];
    tpl["spec"] = full;
    docs.push_back(job);
  }
  return header(p, "Kubernetes manifests of a farm co-simulation") + emit_yaml_documents(docs);
}

std::string readme(const DeployPlan& p, const DeployOptions& o) {
  const std::string agents = std::to_string(p.turbines);
  std::string r;
  r += "# Farm co-simulation deployment: " + p.scenario_name + " (" + p.kind + ")\n\n";
  r += "Generated by `farmsim deploy " + p.kind + "` from `" + p.scenario_in_configs.string() +
       "` in `" + p.configs_root.string() + "` (scenario xxh3_64 `" + p.scenario_hash + "`, " +
       agents + " turbines, run id `" + p.run_id + "`). Regenerate, do not edit:\n\n    " +
       p.regenerate + "\n\n";
  r += "Processes (each in its own container, DDS over unicast to every other's DNS name):\n\n";
  r += "| container | role | DDS vendor | DNS name |\n|---|---|---|---|\n";
  for (const auto& q : p.processes) {
    const std::string name = q.role == "agent" ? "agent " + std::to_string(q.turbine_id) : q.role;
    r += "| " + name + " | " + q.role + " | " + q.vendor + " | `" + q.host + "` |\n";
  }
  if (p.secure) {
    r += "\nDDS Security (docs/security.md): every process runs with `--secure --security " +
         std::string(kSecurityMount) +
         "` and gets only its own participant's files (identity "
         "certificate, private key, permissions) and the shared CA certificates and governance, "
         "from `" +
         p.security_dir.string() + "`" +
         (p.kind == "compose"
              ? " (compose secrets, read-only; FARM_SECURITY overrides the folder on another "
                "host; the services run as FARM_UID:FARM_GID, the owner of the keys)"
              : " (one Secret per participant, `" + o.name +
                    "-security-<participant>`, each pod mounting only its own)") +
         ". The CAs' private keys (`ca-private/`) are never deployed: keep them offline.\n";
  }
  r += "\nThe image is built once, from the project's source tree:\n\n"
       "    docker build -f deploy/docker/Dockerfile -t " +
       o.image + " .\n\n";
  if (p.kind == "compose") {
    r += "## Run with Docker Compose\n\n"
         "    cd <this folder>\n"
         "    mkdir -p results\n"
         "    docker compose -p " +
         o.name +
         " up\n"
         "    docker compose -p " +
         o.name +
         " ps -a      # every container exited 0\n"
         "    docker compose -p " +
         o.name +
         " down\n\n"
         "(`docker-compose`, Debian 12's Compose 1.29, takes the same commands; `.env` beside "
         "compose.yaml sets FARM_UID/FARM_GID, the user the recorder writes the results as.) "
         "`docker compose up` returns when every container has ended (the services leave after "
         "the recorder's Stop). The results folder is `results/" +
         p.run_id + "/` (its `manifest.json` has the `output_hash`, the same as `farmsim run " +
         p.scenario_in_configs.filename().string() +
         " --transport inproc` gives). Do not use `--abort-on-container-exit`: the services end "
         "before the recorder has written the results.\n\n"
         "The configs folder `" +
         p.configs_root.string() +
         "` is mounted read-only in every container; on another host set FARM_CONFIGS to "
         "where it is there (and FARM_RESULTS for the results).\n";
  } else if (o.pods) {
    r += "## Run with podman kube play\n\n"
         "One Pod per process; the pods find each other by name on a podman network with DNS:\n\n"
         "    podman network create " +
         o.name +
         "-net\n"
         "    podman kube play --network " +
         o.name +
         "-net farm.yaml\n"
         "    podman wait " +
         o.name + "-recorder-recorder    # 0: the run is complete\n" +
         "    ls $(podman volume inspect --format '{{.Mountpoint}}' " + o.name + "-results)/" +
         p.run_id +
         "\n"
         "    podman kube down farm.yaml && podman volume rm " +
         o.name +
         "-results\n\n"
         "The scenario comes from the ConfigMap `" +
         o.name + "-scenario`, mounted at `" + p.scenario_mount_dir +
         "`; the files it names from the image's `" + kImageConfigs + "`.\n";
  } else {
    r += "## Run on Kubernetes\n\n"
         "Push the image where the cluster pulls from (or load it into the nodes), then:\n\n"
         "    kubectl apply -f farm.yaml\n"
         "    kubectl -n " +
         o.k8s_namespace + " get pods -l app.kubernetes.io/part-of=" + o.name +
         "\n"
         "    kubectl -n " +
         o.k8s_namespace + " wait --for=condition=complete --timeout=3600s job/" + o.name +
         "-recorder\n"
         "    kubectl -n " +
         o.k8s_namespace + " logs job/" + o.name +
         "-recorder\n\n"
         "The recorder writes `/results/" +
         p.run_id + "` on the claim `" + o.name +
         "-results`. To copy it here:\n\n"
         "    kubectl -n " +
         o.k8s_namespace + " run " + o.name +
         "-results --rm -i -q --restart=Never --image=" + o.image +
         " --overrides='{\"apiVersion\":\"v1\",\"spec\":{\"securityContext\":{\"runAsUser\":" +
         std::to_string(kImageUid) + ",\"fsGroup\":" + std::to_string(kImageUid) +
         "},\"volumes\":[{\"name\":\"r\",\"persistentVolumeClaim\":{\"claimName\":\"" + o.name +
         "-results\"}}],\"containers\":[{\"name\":\"" + o.name + "-results\",\"image\":\"" +
         o.image + "\",\"command\":[\"tar\",\"-C\",\"/results\",\"-cf\",\"-\",\"" + p.run_id +
         "\"],\"volumeMounts\":[{\"name\":\"r\",\"mountPath\":\"/results\"}]}]}}' | tar -xf -\n\n"
         "After the run the services stay idle (FARM_AFTER_RUN=idle) until deleted:\n\n"
         "    kubectl delete -f farm.yaml\n\n"
         "Turbine k + 1 runs in pod `" +
         o.name + "-agent-k` (the StatefulSet ordinal). The scenario comes from the ConfigMap `" +
         o.name + "-scenario`; the files it names come from the image's `" + kImageConfigs + "`.\n";
  }
  return r;
}

std::vector<fs::path> write_deployment(const DeployPlan& plan, const DeployOptions& o,
                                       const fs::path& out) {
  fs::create_directories(out);
  DeployPlan p = plan;
  if (p.secure && p.generate_security) {
    p.security_dir = fs::weakly_canonical(fs::absolute(out)) / "security";
    std::error_code ec;
    if (fs::is_directory(p.security_dir, ec) && !fs::is_empty(p.security_dir, ec)) {
      // Regenerating: the folder made the first time, if it still holds every participant's
      // valid files (else the error names the file and what is wrong).
      for (const auto& q : p.processes)
        transport::check_security_files(transport::security_files(p.security_dir, q.participant));
      if (mixes_vendors(p.processes))
        transport::check_governance_for_mixed_vendors(
            transport::security_files(p.security_dir, "recorder").governance);
    } else {
      SecurityInitOptions init;
      init.dir = p.security_dir;
      init.mixed_vendors = mixes_vendors(p.processes);
      init_security(load_farm_scenario(p.scenario_file), init);
    }
  }
  std::vector<std::pair<fs::path, std::string>> files;
  if (p.kind == "compose") {
    files.emplace_back(out / "compose.yaml", compose_yaml(p, o));
    // Compose reads .env beside the file: the recorder writes the results as the user who
    // generated the deployment (and can read them), not as the image's uid.
    files.emplace_back(out / ".env",
                       "# farmsim deploy compose: the user the recorder writes the "
                       "results as\nFARM_UID=" +
                           std::to_string(::getuid()) + "\nFARM_GID=" + std::to_string(::getgid()) +
                           "\n");
    fs::create_directories(out / "results");
  } else {
    files.emplace_back(out / "farm.yaml", kubernetes_yaml(p, o));
  }
  files.emplace_back(out / "README.md", readme(p, o));
  std::vector<fs::path> written;
  for (const auto& [path, text] : files) {
    const fs::path partial = path.string() + ".partial";
    {
      std::ofstream f(partial, std::ios::binary);
      f << text;
      if (!f) throw std::runtime_error("cannot write " + partial.string());
    }
    fs::rename(partial, path);
    written.push_back(path);
  }
  return written;
}

int deploy_command(const std::string& kind, const fs::path& scenario, const fs::path& out,
                   const DeployOptions& options) {
  const DeployPlan plan = plan_deployment(kind, scenario, options);
  claim_output_folder(out, options.force, "deploy " + kind);
  const auto files = write_deployment(plan, options, out);
  std::printf("%s: %zu turbines, %zu containers, scenario xxh3_64 %s, run id %s\n",
              plan.scenario_name.c_str(), plan.turbines, plan.processes.size(),
              plan.scenario_hash.c_str(), plan.run_id.c_str());
  for (const auto& f : files) std::printf("wrote %s\n", f.string().c_str());
  for (const auto& n : plan.notes) std::printf("note: %s\n", n.c_str());
  return 0;
}

}  // namespace farm::sim::deploy
