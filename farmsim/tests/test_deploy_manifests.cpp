// farmsim deploy: the compose file and the Kubernetes manifests generated from a farm scenario
// (farmsim/lib/deploy/deploy.h) are valid YAML, parsed back here, with one agent per turbine,
// the right image, commands, environment and DDS peers, for farms of 3 and 30 turbines.
#include <gtest/gtest.h>
#include <xxhash.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/config/config_error.h"
#include "farmsim/lib/deploy/deploy.h"
#include "farmsim/lib/deploy/deploy_cli.h"
#include "farmsim/lib/deploy/yaml_value.h"
#include "farmsim/lib/security/security_init.h"
#include "paths.h"
#include "recorder/results/time_series.h"

namespace fs = std::filesystem;
using namespace farm;
using sim::deploy::DeployOptions;
using sim::deploy::DeployPlan;

namespace {

// A configs folder of the test's own, laid out like the project's (scenarios/, farms/,
// controllers/, turbines/), with farms of `turbines` DTU 10 MW and a scenario for each.
class DeployTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir(
        "deploy_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    configs_ = dir_ / "configs";
    fs::create_directories(configs_);
    fs::copy(test::config("turbines"), configs_ / "turbines", fs::copy_options::recursive);
    fs::copy(test::config("controllers"), configs_ / "controllers", fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A row (3 turbines) or a 3 x 10 grid (30 turbines) and a short scenario using it.
  fs::path scenario(int turbines, const std::string& extra = "") {
    const std::string name = "farm" + std::to_string(turbines);
    std::string farm;
    if (turbines == 3) {
      farm =
          "name: row3\nturbines:\n"
          "  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}\n"
          "  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}\n"
          "  - {type: dtu10mw, x_m: 2497.6, y_m: 0.0}\n";
    } else {
      farm = "name: grid\ngrid: {type: dtu10mw, rows: " + std::to_string(turbines / 10) +
             ", columns: 10, spacing_x_d: 5.0, spacing_y_d: 5.0}\n";
    }
    farm +=
        "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
        "wake: {velocity_model: gauss, rotor_points: 3}\n";
    test::write_file(configs_ / "farms" / (name + ".yaml"), farm);
    const fs::path s = configs_ / "scenarios" / (name + ".yaml");
    test::write_file(s, "# a test scenario\nname: " + name + "\nfarm: ../farms/" + name +
                            ".yaml\ncontroller: ../controllers/dtu10mw.yaml\n"
                            "duration_s: 60\ncontrol_step_s: 0.05\noutput_every: 2\nseed: 1\n" +
                            extra);
    return s;
  }

  fs::path dir_, configs_;
};

std::vector<std::string> strings(const YAML::Node& seq) {
  std::vector<std::string> out;
  for (const auto& n : seq) out.push_back(n.as<std::string>());
  return out;
}

// The value after `flag` in a command; "" if absent.
std::string arg(const std::vector<std::string>& cmd, const std::string& flag) {
  auto it = std::find(cmd.begin(), cmd.end(), flag);
  return it == cmd.end() || it + 1 == cmd.end() ? "" : *(it + 1);
}

bool has(const std::vector<std::string>& cmd, const std::string& flag) {
  return std::find(cmd.begin(), cmd.end(), flag) != cmd.end();
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ',') {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

// A quoted scalar: a reader takes it as a string whatever its text ("0" stays "0").
bool quoted(const YAML::Node& n) {
  return n.IsScalar() && n.Tag() == "!";
}

std::string text_hash(const fs::path& file) {
  const std::string t = test::read_file(file);
  return sim::hex64(XXH3_64bits(t.data(), t.size()));
}

void check_compose(const fs::path& scenario, int turbines, const DeployOptions& o,
                   const std::map<std::string, std::string>& vendors) {
  const DeployPlan plan = sim::deploy::plan_deployment("compose", scenario, o);
  const std::string text = sim::deploy::compose_yaml(plan, o);
  const std::string hash = text_hash(scenario);
  EXPECT_NE(text.find("# Docker Compose file"), std::string::npos);
  EXPECT_NE(text.find("scenario xxh3_64 " + hash), std::string::npos) << text.substr(0, 600);
  const YAML::Node doc = YAML::Load(text);
  EXPECT_EQ(doc["x-farmsim"]["scenario_xxh3_64"].as<std::string>(), hash);
  EXPECT_EQ(doc["x-farmsim"]["turbines"].as<int>(), turbines);
  const YAML::Node services = doc["services"];
  ASSERT_TRUE(services.IsMap());
  ASSERT_EQ(services.size(), static_cast<std::size_t>(turbines) + 3);

  std::set<std::string> hostnames;
  for (const auto& kv : services) hostnames.insert(kv.second["hostname"].as<std::string>());
  ASSERT_EQ(hostnames.size(), static_cast<std::size_t>(turbines) + 3);

  const std::string container_scenario =
      "/opt/farmsim/configs/scenarios/" + scenario.filename().string();
  std::set<int> agent_ids;
  for (const auto& kv : services) {
    const std::string name = kv.first.as<std::string>();
    const YAML::Node s = kv.second;
    SCOPED_TRACE(name);
    EXPECT_EQ(s["image"].as<std::string>(), o.image);
    EXPECT_EQ(s["hostname"].as<std::string>(), name);
    const auto cmd = strings(s["command"]);
    ASSERT_FALSE(cmd.empty());
    std::string role = name.rfind("agent-", 0) == 0 ? "agent" : name;
    EXPECT_EQ(cmd[0], role);
    // Every process discovers every other by its host name.
    const auto peers = split(arg(cmd, "--peers"));
    EXPECT_EQ(std::set<std::string>(peers.begin(), peers.end()), hostnames);
    EXPECT_EQ(arg(cmd, "--network"), "peers");
    // Every process in the same mode (Start.real_time must match).
    EXPECT_EQ(std::count(cmd.begin(), cmd.end(), "--real-time"), o.real_time ? 1 : 0);
    const YAML::Node env = s["environment"];
    EXPECT_EQ(env["FARM_DDS_VENDOR"].as<std::string>(), vendors.at(role));
    EXPECT_EQ(env["FARM_DDS_DOMAIN"].as<std::string>(), std::to_string(o.domain_id));
    EXPECT_TRUE(quoted(env["FARM_DDS_DOMAIN"]));
    EXPECT_EQ(env["FARM_RUN_ID"].as<std::string>(), plan.run_id);
    // The configs, read-only, where the scenario's relative paths resolve.
    const YAML::Node cfg = s["volumes"][0];
    EXPECT_EQ(cfg["type"].as<std::string>(), "bind");
    EXPECT_EQ(cfg["target"].as<std::string>(), "/opt/farmsim/configs");
    EXPECT_TRUE(cfg["read_only"].as<bool>());
    EXPECT_NE(cfg["source"].as<std::string>().find(
                  fs::weakly_canonical(scenario).parent_path().parent_path().string()),
              std::string::npos);
    EXPECT_TRUE(s["read_only"].as<bool>());
    EXPECT_EQ(s["restart"].as<std::string>(), "no");
    if (role == "recorder") {
      EXPECT_EQ(cmd[1], container_scenario);
      EXPECT_EQ(arg(cmd, "--transport"), "dds");
      EXPECT_EQ(arg(cmd, "--external"), "plant,farm_controller,agents");
      EXPECT_EQ(arg(cmd, "--dds"), vendors.at("recorder"));
      EXPECT_EQ(arg(cmd, "--domain"), std::to_string(o.domain_id));
      EXPECT_EQ(arg(cmd, "--run-id"), plan.run_id);
      EXPECT_EQ(arg(cmd, "--out"), "/results/" + plan.run_id);
      EXPECT_TRUE(has(cmd, "--no-plots"));
      EXPECT_EQ(s["volumes"][1]["target"].as<std::string>(), "/results");
      EXPECT_FALSE(s["volumes"][1]["read_only"]);
    } else {
      EXPECT_EQ(arg(cmd, "--scenario"), container_scenario);
      EXPECT_EQ(arg(cmd, "--participants-per-host"), std::to_string(o.participants_per_host));
      EXPECT_EQ(s["volumes"].size(), 1u);
    }
    if (role == "agent") {
      const int id = std::stoi(arg(cmd, "--turbine-id"));
      EXPECT_EQ(name, "agent-" + std::to_string(id));
      agent_ids.insert(id);
    }
  }
  // One agent per turbine, ids 1..N.
  ASSERT_EQ(agent_ids.size(), static_cast<std::size_t>(turbines));
  EXPECT_EQ(*agent_ids.begin(), 1);
  EXPECT_EQ(*agent_ids.rbegin(), turbines);
  EXPECT_TRUE(services["plant"] && services["farm-controller"] && services["recorder"]);
}

void check_k8s(const fs::path& scenario, int turbines, const DeployOptions& o,
               const std::map<std::string, std::string>& vendors) {
  const DeployPlan plan = sim::deploy::plan_deployment("k8s", scenario, o);
  const std::string text = sim::deploy::kubernetes_yaml(plan, o);
  const std::string hash = text_hash(scenario);
  EXPECT_NE(text.find("scenario xxh3_64 " + hash), std::string::npos);
  const auto docs = YAML::LoadAll(text);
  std::map<std::string, YAML::Node> by_name;
  std::multiset<std::string> kinds;
  for (const auto& d : docs) {
    ASSERT_TRUE(d["apiVersion"] && d["kind"] && d["metadata"]["name"]);
    kinds.insert(d["kind"].as<std::string>());
    by_name[d["kind"].as<std::string>() + "/" + d["metadata"]["name"].as<std::string>()] = d;
    EXPECT_EQ(d["metadata"]["namespace"].as<std::string>(), o.k8s_namespace);
    EXPECT_EQ(d["metadata"]["annotations"]["farmsim/scenario-xxh3-64"].as<std::string>(), hash);
  }
  EXPECT_EQ(kinds,
            (std::multiset<std::string>{"ConfigMap", "Service", "PersistentVolumeClaim",
                                        "StatefulSet", "StatefulSet", "StatefulSet", "Job"}));
  const std::string& n = o.name;
  const std::string file = scenario.filename().string();

  // The ConfigMap holds the scenario byte for byte.
  const YAML::Node cm = by_name.at("ConfigMap/" + n + "-scenario");
  EXPECT_EQ(cm["data"][file].as<std::string>(), test::read_file(scenario));

  // The headless Service of the DDS peers: every pod's name from its start.
  const YAML::Node svc = by_name.at("Service/" + n + "-dds");
  EXPECT_EQ(svc["spec"]["clusterIP"].as<std::string>(), "None");
  EXPECT_TRUE(svc["spec"]["publishNotReadyAddresses"].as<bool>());
  EXPECT_EQ(svc["spec"]["selector"]["app.kubernetes.io/part-of"].as<std::string>(), n);
  EXPECT_EQ(svc["spec"]["ports"].size(), 2u * static_cast<unsigned>(o.participants_per_host));
  EXPECT_EQ(svc["spec"]["ports"][0]["port"].as<int>(), 7400 + 250 * o.domain_id + 10);
  EXPECT_EQ(svc["spec"]["ports"][0]["protocol"].as<std::string>(), "UDP");

  // The DNS names the pods get, which must be exactly the peers.
  const std::string domain = "." + n + "-dds." + o.k8s_namespace + ".svc." + o.cluster_domain;
  std::set<std::string> pod_names;
  std::vector<std::string> peers_seen;
  auto check_pod = [&](const YAML::Node& tpl, const std::string& role) -> std::vector<std::string> {
    SCOPED_TRACE(role);
    const YAML::Node spec = tpl["spec"];
    EXPECT_EQ(tpl["metadata"]["labels"]["app.kubernetes.io/part-of"].as<std::string>(), n);
    EXPECT_TRUE(spec["securityContext"]["runAsNonRoot"].as<bool>());
    EXPECT_EQ(spec["securityContext"]["runAsUser"].as<int>(), 10001);
    EXPECT_EQ(spec["containers"].size(), 1u);
    const YAML::Node c = spec["containers"][0];
    EXPECT_EQ(c["image"].as<std::string>(), o.image);
    const auto cmd = strings(c["args"]);
    EXPECT_FALSE(c["command"]);  // the image's entrypoint (farm-role) runs the role
    EXPECT_EQ(cmd.at(0), role);
    peers_seen = split(arg(cmd, "--peers"));
    std::map<std::string, std::string> env;
    for (const auto& e : c["env"]) {
      // Kubernetes takes env values as strings only: each reads as one.
      const std::string v = e["value"].as<std::string>();
      EXPECT_TRUE(quoted(e["value"]) || !sim::deploy::plain_scalar_changes_type(v)) << v;
      env[e["name"].as<std::string>()] = v;
    }
    EXPECT_EQ(env.at("FARM_DDS_VENDOR"), vendors.at(role));
    EXPECT_EQ(env.at("FARM_DDS_DOMAIN"), std::to_string(o.domain_id));
    EXPECT_EQ(env.at("FARM_RUN_ID"), plan.run_id);
    EXPECT_EQ(env.count("FARM_AFTER_RUN"), role == "recorder" ? 0u : 1u);
    for (const auto& e : c["env"]) {
      if (e["name"].as<std::string>() == "FARM_DDS_DOMAIN") {
        EXPECT_TRUE(quoted(e["value"]));
      }
    }
    EXPECT_TRUE(c["resources"]["requests"]["cpu"]);
    EXPECT_TRUE(c["resources"]["requests"]["memory"]);
    EXPECT_TRUE(c["resources"]["limits"]["memory"]);
    EXPECT_FALSE(c["securityContext"]["allowPrivilegeEscalation"].as<bool>());
    EXPECT_TRUE(c["securityContext"]["readOnlyRootFilesystem"].as<bool>());
    const YAML::Node mount = c["volumeMounts"][0];
    EXPECT_EQ(mount["mountPath"].as<std::string>(), "/opt/farmsim/configs/scenarios/" + file);
    EXPECT_EQ(mount["subPath"].as<std::string>(), file);
    EXPECT_TRUE(mount["readOnly"].as<bool>());
    EXPECT_EQ(spec["volumes"][0]["configMap"]["name"].as<std::string>(), n + "-scenario");
    if (role == "recorder") {
      EXPECT_EQ(cmd.at(1), "/opt/farmsim/configs/scenarios/" + file);
      EXPECT_EQ(arg(cmd, "--external"), "plant,farm_controller,agents");
      EXPECT_EQ(arg(cmd, "--out"), "/results/" + plan.run_id);
    } else {
      EXPECT_EQ(arg(cmd, "--scenario"), "/opt/farmsim/configs/scenarios/" + file);
    }
    return cmd;
  };

  for (const std::string role : {"plant", "farm-controller", "agent"}) {
    const YAML::Node ss = by_name.at("StatefulSet/" + n + "-" + role);
    const int replicas = ss["spec"]["replicas"].as<int>();
    EXPECT_EQ(replicas, role == "agent" ? turbines : 1);
    EXPECT_EQ(ss["spec"]["serviceName"].as<std::string>(), n + "-dds");
    EXPECT_EQ(ss["spec"]["podManagementPolicy"].as<std::string>(), "Parallel");
    EXPECT_EQ(
        ss["spec"]["selector"]["matchLabels"]["app.kubernetes.io/name"].as<std::string>(),
        ss["spec"]["template"]["metadata"]["labels"]["app.kubernetes.io/name"].as<std::string>());
    for (int k = 0; k < replicas; ++k)
      pod_names.insert(n + "-" + role + "-" + std::to_string(k) + domain);
    const auto cmd = check_pod(ss["spec"]["template"], role);
    // Ordinal k runs turbine k + 1 (farm-role turns the flag into --turbine-id).
    EXPECT_EQ(has(cmd, "--turbine-id-from-ordinal"), role == "agent");
    EXPECT_FALSE(has(cmd, "--turbine-id"));
    EXPECT_EQ(arg(cmd, "--participants-per-host"), std::to_string(o.participants_per_host));
    EXPECT_EQ(std::set<std::string>(peers_seen.begin(), peers_seen.end()).size(),
              static_cast<std::size_t>(turbines) + 3);
  }
  const YAML::Node job = by_name.at("Job/" + n + "-recorder");
  const YAML::Node pod = job["spec"]["template"];
  EXPECT_EQ(pod["spec"]["hostname"].as<std::string>(), n + "-recorder");
  EXPECT_EQ(pod["spec"]["subdomain"].as<std::string>(), n + "-dds");
  EXPECT_EQ(pod["spec"]["restartPolicy"].as<std::string>(), "Never");
  EXPECT_EQ(job["spec"]["backoffLimit"].as<int>(), 0);
  pod_names.insert(n + "-recorder" + domain);
  check_pod(pod, "recorder");
  bool claims_results = false;
  for (const auto& v : pod["spec"]["volumes"])
    claims_results = claims_results ||
                     (v["persistentVolumeClaim"] &&
                      v["persistentVolumeClaim"]["claimName"].as<std::string>() == n + "-results");
  EXPECT_TRUE(claims_results);
  EXPECT_TRUE(by_name.count("PersistentVolumeClaim/" + n + "-results"));
  // The peers are exactly the pods' DNS names: turbine agents 0..N-1, plant, farm controller,
  // recorder.
  EXPECT_EQ(std::set<std::string>(peers_seen.begin(), peers_seen.end()), pod_names);
  EXPECT_EQ(pod_names.size(), static_cast<std::size_t>(turbines) + 3);
}

const std::map<std::string, std::string> kAllCyclone = {{"plant", "cyclone"},
                                                        {"agent", "cyclone"},
                                                        {"farm-controller", "cyclone"},
                                                        {"recorder", "cyclone"}};

}  // namespace

TEST(DeployYaml, StringsThatLookLikeOtherTypesAreQuoted) {
  for (const char* s : {"0", "7410", "1e3", "0x1F", "0o17", "1_000", "1:30", "-1", ".5", "true",
                        "no", "Off", "~", "null", "", ".inf", "-.Inf", ".NaN"})
    EXPECT_TRUE(sim::deploy::plain_scalar_changes_type(s)) << s;
  for (const char* s : {"cyclone", "farm-agent-0", "100m", "64Mi", "v1", "a,b", "/results", "1Gi",
                        "farmsim:latest"})
    EXPECT_FALSE(sim::deploy::plain_scalar_changes_type(s)) << s;
  sim::deploy::YamlValue doc;
  doc["zero"] = "0";
  doc["n"] = 0;
  doc["yes"] = "yes";
  doc["empty_map"] = sim::deploy::YamlValue::map();
  doc["list"] = sim::deploy::YamlValue::sequence({"a", "1"});
  doc["text"] = sim::deploy::YamlValue::literal("line 1\n  indented: 2\n# not a comment\n");
  doc["odd"] = sim::deploy::YamlValue::literal("  leading spaces\nno final newline");
  const YAML::Node back = YAML::Load(sim::deploy::emit_yaml(doc));
  EXPECT_TRUE(quoted(back["zero"]));
  EXPECT_EQ(back["zero"].as<std::string>(), "0");
  EXPECT_FALSE(quoted(back["n"]));
  EXPECT_TRUE(quoted(back["yes"]));
  EXPECT_TRUE(back["empty_map"].IsMap());
  EXPECT_EQ(back["empty_map"].size(), 0u);
  EXPECT_TRUE(quoted(back["list"][1]));
  EXPECT_EQ(back["text"].as<std::string>(), "line 1\n  indented: 2\n# not a comment\n");
  EXPECT_EQ(back["odd"].as<std::string>(), "  leading spaces\nno final newline");
  // Keys keep their order.
  std::vector<std::string> keys;
  for (const auto& kv : back) keys.push_back(kv.first.as<std::string>());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"zero", "n", "yes", "empty_map", "list", "text", "odd"}));
}

TEST_F(DeployTest, ComposeThreeTurbines) {
  check_compose(scenario(3), 3, DeployOptions{}, kAllCyclone);
}

TEST_F(DeployTest, ComposeThirtyTurbines) {
  DeployOptions o;
  o.image = "registry.example:5000/farm/farmsim:1.2";
  o.domain_id = 12;
  check_compose(scenario(30), 30, o, kAllCyclone);
}

TEST_F(DeployTest, KubernetesThreeTurbines) {
  check_k8s(scenario(3), 3, DeployOptions{}, kAllCyclone);
}

TEST_F(DeployTest, KubernetesThirtyTurbines) {
  DeployOptions o;
  o.image = "registry.example:5000/farm/farmsim:1.2";
  o.name = "row";
  o.k8s_namespace = "wind";
  o.cluster_domain = "k8s.internal";
  o.domain_id = 3;
  o.participants_per_host = 2;
  check_k8s(scenario(30), 30, o, kAllCyclone);
}

TEST_F(DeployTest, PlantOnFastAgentsOnCyclone) {
  DeployOptions o;
  o.vendor = "cyclone";
  o.plant_vendor = "fast";
  o.farm_controller_vendor = "fast";
  const std::map<std::string, std::string> v = {{"plant", "fast"},
                                                {"agent", "cyclone"},
                                                {"farm-controller", "fast"},
                                                {"recorder", "cyclone"}};
  const auto s = scenario(3);
  check_compose(s, 3, o, v);
  check_k8s(s, 3, o, v);
}

TEST_F(DeployTest, RealTimeOnEveryProcess) {
  DeployOptions o;
  o.real_time = true;
  check_compose(scenario(3), 3, o, kAllCyclone);
}

TEST_F(DeployTest, ShippedScenarioUsesTheImageConfigs) {
  const fs::path s = test::config("scenarios/farm_row5_derate_upstream.yaml");
  const DeployPlan plan = sim::deploy::plan_deployment("k8s", s, DeployOptions{});
  EXPECT_EQ(plan.configs_root, fs::weakly_canonical(test::config("")));
  EXPECT_EQ(plan.scenario_in_container,
            "/opt/farmsim/configs/scenarios/farm_row5_derate_upstream.yaml");
  EXPECT_TRUE(plan.notes.empty());
  EXPECT_EQ(plan.turbines, 5u);
  EXPECT_EQ(plan.run_id, "farm-farm-row5-derate-upstream");
  check_k8s(s, 5, DeployOptions{}, kAllCyclone);
  check_compose(s, 5, DeployOptions{}, kAllCyclone);
  // A scenario outside the project's configs: the image's files are used, which is said.
  const DeployPlan own = sim::deploy::plan_deployment("k8s", scenario(3), DeployOptions{});
  ASSERT_EQ(own.notes.size(), 1u);
  EXPECT_NE(own.notes[0].find("image"), std::string::npos);
}

TEST_F(DeployTest, WritesFilesDeterministically) {
  const auto s = scenario(3);
  const fs::path out = dir_ / "out";
  const auto a = sim::deploy::write_deployment(
      sim::deploy::plan_deployment("compose", s, DeployOptions{}), DeployOptions{}, out);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].filename(), "compose.yaml");
  EXPECT_EQ(a[1].filename(), ".env");
  EXPECT_EQ(a[2].filename(), "README.md");
  EXPECT_NE(test::read_file(out / ".env").find("FARM_UID=" + std::to_string(::getuid())),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(out / "results"));
  const std::string first = test::read_file(out / "compose.yaml");
  sim::deploy::write_deployment(sim::deploy::plan_deployment("compose", s, DeployOptions{}),
                                DeployOptions{}, out);
  EXPECT_EQ(test::read_file(out / "compose.yaml"), first);
  const auto k = sim::deploy::write_deployment(
      sim::deploy::plan_deployment("k8s", s, DeployOptions{}), DeployOptions{}, out / "k8s");
  EXPECT_EQ(k[0].filename(), "farm.yaml");
  EXPECT_NE(test::read_file(out / "k8s" / "README.md").find("kubectl apply -f farm.yaml"),
            std::string::npos);
  EXPECT_NE(test::read_file(out / "README.md").find("docker compose up"), std::string::npos);
}

TEST_F(DeployTest, CommandLine) {
  const auto s = scenario(3);
  CLI::App app;
  sim::deploy::DeployCli cli(app);
  const fs::path out = dir_ / "cli";
  std::vector<std::string> args = {"deploy",     "k8s",          s.string(), "--out",
                                   out.string(), "--name",       "north",    "--domain",
                                   "9",          "--dds-agents", "fast"};
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector last argument first
  app.parse(args);
  ASSERT_TRUE(cli.parsed());
  EXPECT_EQ(cli.options().domain_id, 9);
  EXPECT_EQ(cli.options().agents_vendor.value_or(""), "fast");
  EXPECT_EQ(cli.run(), 0);
  const std::string text = test::read_file(out / "farm.yaml");
  EXPECT_NE(text.find("north-agent-2.north-dds.default.svc.cluster.local"), std::string::npos);
  EXPECT_NE(text.find("farmsim deploy k8s " + s.string() +
                      " --out DIR --dds-agents fast --domain 9 --name north"),
            std::string::npos);
}

TEST_F(DeployTest, RejectsWhatContainersCannotRun) {
  auto expect_error = [&](const fs::path& s, const DeployOptions& o, const std::string& part) {
    try {
      sim::deploy::plan_deployment("compose", s, o);
      ADD_FAILURE() << "no error, expected one with '" << part << "'";
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const auto s = scenario(3);
  DeployOptions o;
  o.name = "Farm_1";
  expect_error(s, o, "--name");
  o = {};
  o.vendor = "opendds";
  expect_error(s, o, "--dds");
  o = {};
  o.domain_id = 233;
  expect_error(s, o, "--domain");
  o = {};
  o.run_id = "two words";
  expect_error(s, o, "--run-id");
  o = {};
  o.configs = dir_ / "configs" / "farms";  // does not hold the scenario
  expect_error(s, o, "--configs");
  try {
    sim::deploy::plan_deployment("swarm", s, DeployOptions{});
    ADD_FAILURE() << "no error for an unknown kind";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("compose | k8s"), std::string::npos);
  }
  // A file the scenario names by an absolute path, or outside the configs folder.
  const fs::path controller = (configs_ / "controllers" / "dtu10mw.yaml").string();
  test::write_file(configs_ / "scenarios" / "absolute.yaml",
                   "name: absolute\nfarm: ../farms/farm3.yaml\ncontroller: " + controller.string() +
                       "\nduration_s: 60\ncontrol_step_s: 0.05\noutput_every: 2\nseed: 1\n");
  expect_error(configs_ / "scenarios" / "absolute.yaml", DeployOptions{}, "absolute path");
  fs::copy(configs_ / "controllers", dir_ / "elsewhere", fs::copy_options::recursive);
  test::write_file(configs_ / "scenarios" / "outside.yaml",
                   "name: outside\nfarm: ../farms/farm3.yaml\ncontroller: "
                   "../../elsewhere/dtu10mw.yaml\nduration_s: 60\ncontrol_step_s: 0.05\n"
                   "output_every: 2\nseed: 1\n");
  expect_error(configs_ / "scenarios" / "outside.yaml", DeployOptions{}, "outside");
  // ... unless --configs takes a folder that holds them all.
  DeployOptions wide;
  wide.configs = dir_;
  const DeployPlan p =
      sim::deploy::plan_deployment("compose", configs_ / "scenarios" / "outside.yaml", wide);
  EXPECT_EQ(p.scenario_in_container, "/opt/farmsim/configs/configs/scenarios/outside.yaml");
  // A bad scenario is the loader's error.
  test::write_file(configs_ / "scenarios" / "bad.yaml", "name: bad\nfarm: ../farms/none.yaml\n");
  EXPECT_THROW(sim::deploy::plan_deployment("compose", configs_ / "scenarios" / "bad.yaml", {}),
               core::ConfigError);
}

// --secure: the security folder made into OUT/security (keys 0600 in 0700 folders); each
// compose service and each Kubernetes pod gets exactly its own participant's files and the
// shared CA certificates and governance; no key in a ConfigMap; the Secrets hold the files'
// bytes.
namespace {

std::string base64_decode(const std::string& text) {
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto k = alphabet.find(c);
    if (k == std::string::npos) continue;
    v = (v << 6) | static_cast<std::uint32_t>(k);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((v >> bits) & 0xff);
    }
  }
  return out;
}

std::string participant_of(const YAML::Node& command) {
  const auto cmd = strings(command);
  if (cmd[0] == "recorder") return "recorder";
  if (cmd[0] == "plant") return "plant";
  if (cmd[0] == "farm-controller") return "farm_controller";
  return "agent_" + arg(cmd, "--turbine-id");
}

}  // namespace

TEST_F(DeployTest, SecuredComposeGivesEachServiceOnlyItsOwnFiles) {
  const auto s = scenario(3);
  DeployOptions o;
  o.secure = true;
  const fs::path out = dir_ / "secure";
  sim::deploy::write_deployment(sim::deploy::plan_deployment("compose", s, o), o, out);
  const fs::path sec = fs::weakly_canonical(out / "security");
  for (const std::string p :
       {"plant", "farm_controller", "recorder", "agent_1", "agent_2", "agent_3"}) {
    const auto key = fs::status(sec / p / "key.pem").permissions();
    EXPECT_EQ(key & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write) << p;
    EXPECT_EQ(fs::status(sec / p).permissions() & fs::perms::all, fs::perms::owner_all) << p;
  }
  const YAML::Node doc = YAML::LoadFile((out / "compose.yaml").string());
  const YAML::Node secrets = doc["secrets"];
  ASSERT_TRUE(secrets.IsMap());
  EXPECT_EQ(secrets.size(), 8u);  // ca, governance and one per participant
  EXPECT_EQ(secrets["ca"]["file"].as<std::string>(), "${FARM_SECURITY:-" + sec.string() + "}/ca");
  EXPECT_EQ(secrets["governance"]["file"].as<std::string>(),
            "${FARM_SECURITY:-" + sec.string() + "}/governance.p7s");
  std::set<std::string> seen;
  for (const auto& kv : doc["services"]) {
    const std::string name = kv.first.as<std::string>();
    const YAML::Node svc = kv.second;
    const auto cmd = strings(svc["command"]);
    const std::string participant = participant_of(svc["command"]);
    seen.insert(participant);
    EXPECT_TRUE(has(cmd, "--secure")) << name;
    EXPECT_EQ(arg(cmd, "--security"), sim::deploy::kSecurityMount) << name;
    EXPECT_EQ(svc["user"].as<std::string>(), "${FARM_UID:-10001}:${FARM_GID:-10001}") << name;
    std::map<std::string, std::string> mounted;
    for (const auto& e : svc["secrets"])
      mounted[e["source"].as<std::string>()] = e["target"].as<std::string>();
    const std::string m = sim::deploy::kSecurityMount;
    const std::map<std::string, std::string> expected = {{"ca", m + "/ca"},
                                                         {"governance", m + "/governance.p7s"},
                                                         {participant, m + "/" + participant}};
    EXPECT_EQ(mounted, expected) << name;
    EXPECT_EQ(secrets[participant]["file"].as<std::string>(),
              "${FARM_SECURITY:-" + sec.string() + "}/" + participant);
  }
  EXPECT_EQ(seen.size(), 6u);
  // The CAs' private keys are never a secret.
  EXPECT_EQ(test::read_file(out / "compose.yaml").find("ca-private"), std::string::npos);
  // Regenerating reuses the folder and gives the same file.
  const std::string first = test::read_file(out / "compose.yaml");
  const std::string cert = test::read_file(sec / "plant" / "cert_fast.pem");
  sim::deploy::write_deployment(sim::deploy::plan_deployment("compose", s, o), o, out);
  EXPECT_EQ(test::read_file(out / "compose.yaml"), first);
  EXPECT_EQ(test::read_file(sec / "plant" / "cert_fast.pem"), cert);
}

TEST_F(DeployTest, SecuredKubernetesMountsOneSecretPerPod) {
  const auto s = scenario(3);
  DeployOptions o;
  o.secure = true;
  const fs::path out = dir_ / "k8s";
  sim::deploy::write_deployment(sim::deploy::plan_deployment("k8s", s, o), o, out);
  const fs::path sec = out / "security";
  const auto docs = YAML::LoadAllFromFile((out / "farm.yaml").string());
  std::map<std::string, YAML::Node> secrets;  // by participant
  std::set<std::string> pods_of;              // participants of the pod templates
  std::vector<std::string> agent_hosts;
  for (const auto& d : docs) {
    const std::string kind = d["kind"].as<std::string>();
    if (kind == "ConfigMap") {
      for (const auto& kv : d["data"]) {
        const std::string text = kv.second.as<std::string>();
        EXPECT_EQ(text.find("PRIVATE KEY"), std::string::npos);
        EXPECT_EQ(text.find("BEGIN CERTIFICATE"), std::string::npos);
      }
      continue;
    }
    if (kind == "Secret") {
      const std::string participant =
          d["metadata"]["labels"]["farmsim/participant"].as<std::string>();
      EXPECT_EQ(d["metadata"]["name"].as<std::string>(), "farm-security-" + participant);
      secrets[participant] = d;
      continue;
    }
    YAML::Node spec;
    if (kind == "StatefulSet") {
      EXPECT_EQ(d["spec"]["replicas"].as<int>(), 1) << d["metadata"]["name"];
      spec = d["spec"]["template"]["spec"];
    } else if (kind == "Job") {
      spec = d["spec"]["template"]["spec"];
    } else {
      continue;
    }
    const YAML::Node c = spec["containers"][0];
    const auto cmd = strings(c["args"]);
    const std::string participant = participant_of(c["args"]);
    pods_of.insert(participant);
    EXPECT_TRUE(has(cmd, "--secure"));
    EXPECT_EQ(arg(cmd, "--security"), sim::deploy::kSecurityMount);
    EXPECT_FALSE(has(cmd, "--turbine-id-from-ordinal"));
    if (cmd[0] == "agent") {
      EXPECT_EQ(d["metadata"]["name"].as<std::string>(), "farm-agent-" + arg(cmd, "--turbine-id"));
    }
    // Exactly one Secret volume: its own, read-only 0440 (root's files, read through fsGroup).
    std::vector<std::string> secret_volumes;
    for (const auto& v : spec["volumes"]) {
      EXPECT_FALSE(v["configMap"] && v["name"].as<std::string>() != "scenario");
      if (!v["secret"]) continue;
      secret_volumes.push_back(v["secret"]["secretName"].as<std::string>());
      EXPECT_EQ(v["secret"]["defaultMode"].as<int>(), 0440);
      std::set<std::string> paths;
      for (const auto& item : v["secret"]["items"]) paths.insert(item["path"].as<std::string>());
      const std::set<std::string> expected = {"ca/identity_ca.pem",
                                              "ca/permissions_ca.pem",
                                              "governance.p7s",
                                              participant + "/cert_cyclone.pem",
                                              participant + "/cert_fast.pem",
                                              participant + "/key.pem",
                                              participant + "/permissions.p7s"};
      EXPECT_EQ(paths, expected);
    }
    std::string label = participant;
    std::replace(label.begin(), label.end(), '_', '-');
    EXPECT_EQ(secret_volumes, std::vector<std::string>{"farm-security-" + label});
    EXPECT_EQ(spec["securityContext"]["fsGroup"].as<int>(), 10001);
    // The main container mounts the copy read-only; the init container reads the Secret.
    bool mounted = false;
    for (const auto& m : c["volumeMounts"]) {
      if (m["name"].as<std::string>() == "security") {
        mounted = true;
        EXPECT_EQ(m["mountPath"].as<std::string>(), sim::deploy::kSecurityMount);
        EXPECT_TRUE(m["readOnly"].as<bool>());
      }
      EXPECT_NE(m["name"].as<std::string>(), "security-secret");
    }
    EXPECT_TRUE(mounted);
    ASSERT_EQ(spec["initContainers"].size(), 1u);
    const std::string copy = spec["initContainers"][0]["command"][2].as<std::string>();
    EXPECT_NE(copy.find("umask 077"), std::string::npos);
    EXPECT_NE(copy.find(participant + "/key.pem"), std::string::npos);
    const auto peers = split(arg(cmd, "--peers"));
    if (agent_hosts.empty())
      for (const auto& h : peers)
        if (h.rfind("farm-agent-", 0) == 0) agent_hosts.push_back(h);
  }
  EXPECT_EQ(pods_of.size(), 6u);
  EXPECT_EQ(agent_hosts,
            (std::vector<std::string>{"farm-agent-1-0.farm-dds.default.svc.cluster.local",
                                      "farm-agent-2-0.farm-dds.default.svc.cluster.local",
                                      "farm-agent-3-0.farm-dds.default.svc.cluster.local"}));
  // One Secret per participant, whose data decode to the files' bytes.
  ASSERT_EQ(secrets.size(), 6u);
  for (const auto& [label, secret] : secrets) {
    const std::string participant = label == "farm-controller"      ? "farm_controller"
                                    : label.rfind("agent-", 0) == 0 ? "agent_" + label.substr(6)
                                                                    : label;
    const std::map<std::string, fs::path> files = {
        {"identity_ca.pem", sec / "ca" / "identity_ca.pem"},
        {"permissions_ca.pem", sec / "ca" / "permissions_ca.pem"},
        {"governance.p7s", sec / "governance.p7s"},
        {"cert_cyclone.pem", sec / participant / "cert_cyclone.pem"},
        {"cert_fast.pem", sec / participant / "cert_fast.pem"},
        {"key.pem", sec / participant / "key.pem"},
        {"permissions.p7s", sec / participant / "permissions.p7s"}};
    ASSERT_EQ(secret["data"].size(), files.size()) << label;
    for (const auto& [key, file] : files)
      EXPECT_EQ(base64_decode(secret["data"][key].as<std::string>()), test::read_file(file))
          << label << " " << key;
  }
}

TEST_F(DeployTest, SecuredTakesMixedVendorsAndRejectsSecurityWithoutSecure) {
  const auto s = scenario(3);
  DeployOptions mixed;  // each participant has an identity for either vendor
  mixed.secure = true;
  mixed.plant_vendor = "fast";
  const auto plan = sim::deploy::plan_deployment("compose", s, mixed);
  std::set<std::string> vendors;
  for (const auto& q : plan.processes) vendors.insert(q.vendor);
  EXPECT_EQ(vendors, (std::set<std::string>{"cyclone", "fast"}));
  // Its own security set protects each submessage, as both vendors need; a folder made for one
  // vendor (each RTPS message protected) is refused, naming the key and the fix.
  const fs::path out = dir_ / "secure_mixed";
  sim::deploy::write_deployment(plan, mixed, out);
  const std::string governance = test::read_file(out / "security" / "governance.xml");
  EXPECT_NE(governance.find("<rtps_protection_kind>NONE</rtps_protection_kind>"), std::string::npos)
      << governance;
  EXPECT_NE(governance.find("<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"),
            std::string::npos)
      << governance;
  const fs::path one_vendor = dir_ / "one_vendor_security";
  sim::SecurityInitOptions init;
  init.dir = one_vendor;
  init.valid_days = 1;
  sim::init_security(sim::load_farm_scenario(s), init);
  DeployOptions mixed_with_one_vendor_files = mixed;
  mixed_with_one_vendor_files.security = one_vendor;
  try {
    sim::deploy::plan_deployment("compose", s, mixed_with_one_vendor_files);
    ADD_FAILURE() << "a governance with RTPS protection was accepted for both vendors";
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("governance.p7s: rtps_protection_kind: NONE"), std::string::npos) << what;
    EXPECT_NE(what.find("--mixed-vendors"), std::string::npos) << what;
  }
  DeployOptions loose;
  loose.security = dir_;
  try {
    sim::deploy::plan_deployment("compose", s, loose);
    ADD_FAILURE() << "--security without --secure was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--security"), std::string::npos) << e.what();
  }
  DeployOptions empty;
  empty.secure = true;
  empty.security = dir_ / "configs";  // no security files in it
  try {
    sim::deploy::plan_deployment("compose", s, empty);
    ADD_FAILURE() << "a folder without security files was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("identity_ca.pem"), std::string::npos) << e.what();
  }
}
