#include "farmsim/lib/security/security_init.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>

#include "core/config/config_error.h"
#include "scenario/farm_references.h"
#include "transport/bus.h"
#include "transport/security/identity.h"

namespace farm::sim {

namespace fs = std::filesystem;

namespace {

constexpr transport::Vendor kIdentityVendors[] = {transport::Vendor::kCyclone,
                                                  transport::Vendor::kFast};

// The openssl configuration of the requests and extensions (written into DIR/ca-private).
constexpr const char* kOpensslConfig = R"([req]
distinguished_name = dn
prompt = no
[dn]
O = farmsim
[v3_ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[v3_leaf]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
)";

void write_file(const fs::path& file, const std::string& text, mode_t mode) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0)
    throw core::ConfigError(file.string(), "security init",
                            std::string("cannot write: ") + std::strerror(errno));
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()))
    throw core::ConfigError(file.string(), "security init", "short write");
  ::chmod(file.c_str(), mode);
}

void make_dir(const fs::path& dir, mode_t mode) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw core::ConfigError(dir.string(), "security init", "cannot create it: " + ec.message());
  ::chmod(dir.c_str(), mode);
}

void new_key(const fs::path& key) {
  run_openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out",
               key.string()});
  ::chmod(key.c_str(), 0600);
}

std::string utc_text(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::gmtime_r(&tt, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

std::string serial() {
  std::random_device rd;
  char text[40];
  std::snprintf(text, sizeof text, "0x%08x%08x", rd(), rd());
  return text;
}

// Domains 0..230: the highest id Cyclone's governance and permissions parsers accept (DDS
// Security 1.1 domain ids end at 230; farmsim's leased domains are below it).
constexpr int kMaxSecuredDomainId = 230;

std::string domains_xml() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxSecuredDomainId) +
         "</max></id_range></domains>";
}

std::string topics_xml(const std::vector<std::string>& types) {
  std::string s = "<topics>";
  for (const auto& t : types) s += "<topic>farm/" + t + "</topic>";
  return s + "</topics>";
}

// One <publish> or <subscribe> criterion: the topics, in the default partition or in `partition`.
std::string criterion(const char* kind, const std::vector<std::string>& types,
                      const std::string& partition = "") {
  std::string s = std::string("<") + kind + ">" + topics_xml(types);
  if (!partition.empty()) s += "<partitions><partition>" + partition + "</partition></partitions>";
  return s + "</" + kind + ">";
}

// One vendor: the data are protected per RTPS message (rtps_protection_kind): encrypt, AES-GCM
// over the whole message, or sign, a GMAC over it; either way every submessage of the message
// (data with its serialized payload, heartbeats, acknacks) is covered by one transformation, the
// cheapest on both vendors (bench/README.md, "DDS Security": at 10 turbines encrypted, 1.5x the
// plain step on Cyclone against 1.7x per submessage, 2.2x on Fast DDS against 2.8x).
// Both vendors (mixed_vendors): per submessage (metadata_protection_kind), which covers a data
// submessage's serialized payload too. With RTPS protection Cyclone 0.10 ends its side of a
// handshake without waiting for the remote's crypto tokens, so a lost final message is never
// sent again, and Fast DDS 2.9.1 loses some (docs/security.md, "Vendors"): farms of both
// vendors then fail at start. Never per payload (data_protection_kind): Fast DDS 2.9.1 cannot
// decode a payload of SIGN ("Error decoding encoded payload", no sample delivered).
std::string governance_xml(PayloadProtection protection, bool mixed_vendors) {
  const char* kind = protection == PayloadProtection::kEncrypt ? "ENCRYPT" : "SIGN";
  const char* rtps = mixed_vendors ? "NONE" : kind;
  const char* metadata = mixed_vendors ? kind : "NONE";
  return std::string(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      )") +
         domains_xml() + R"(
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>)" +
         rtps + R"(</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>)" +
         metadata + R"(</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

// What a participant may publish and subscribe (the table in security_init.h).
std::string rules_xml(const std::string& p) {
  const std::string every = transport::kEveryTurbinePartition;
  const std::vector<std::string> control_in = {"Announce", "Start", "Stop"};
  const std::vector<std::string> control_out = {"Announce", "ParticipantReport", "Stop"};
  const std::vector<std::string> all = {"*"};
  std::string r;
  if (p == "plant") {
    r += criterion("publish", control_out);
    r += criterion("publish", {"PlantTruth", "PlantRecord"});
    r += criterion("publish", {"TurbineMeasurement", "TurbineTrim"}, every);
    r += criterion("subscribe", control_in);
    r += criterion("subscribe", {"TurbineCommand", "TurbineStatus"}, every);
  } else if (p == "farm_controller") {
    r += criterion("publish", control_out);
    r += criterion("publish", {"FarmStatus", "StatusRecord"});
    r += criterion("publish", {"FarmReference"}, every);
    r += criterion("subscribe", control_in);
    r += criterion("subscribe", {"TurbineStatus"}, every);
  } else if (p == "recorder") {
    r += criterion("publish", {"Announce", "ParticipantReport", "Start", "Stop"});
    r += criterion("subscribe", all);
    r += criterion("subscribe", all, every);
  } else if (p.rfind("agent_", 0) == 0) {
    const std::string own = "farm.turbine." + p.substr(6);
    r += criterion("publish", control_out);
    r += criterion("publish", {"TurbineCommand", "TurbineStatus"}, own);
    r += criterion("subscribe", control_in);
    r += criterion("subscribe", {"TurbineMeasurement", "TurbineTrim", "FarmReference"}, own);
  } else {  // observer_<k>
    r += criterion("publish", {"Announce"});
    r += criterion("subscribe", all);
    r += criterion("subscribe", all, every);
  }
  return r;
}

}  // namespace

void run_openssl(const std::vector<std::string>& args) {
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::vector<std::string> copy = {"openssl"};
  copy.insert(copy.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    ::execvp("openssl", argv.data());
    std::fprintf(stderr, "cannot run openssl: %s\n", std::strerror(errno));
    ::_exit(127);
  }
  ::close(out[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command = "openssl";
    for (const auto& a : args) command += " " + a;
    throw core::ConfigError("openssl", command,
                            "success (the openssl command line tool, Debian package openssl), "
                            "got: " +
                                (text.empty() ? std::string("no output") : text));
  }
}

std::vector<std::string> security_participants(const FarmScenario& scenario, int observers) {
  std::vector<std::string> p = {"plant", "farm_controller", "recorder"};
  for (const auto id : turbine_ids(scenario)) p.push_back("agent_" + std::to_string(id));
  for (int k = 1; k <= observers; ++k) p.push_back("observer_" + std::to_string(k));
  return p;
}

// One grant per identity of the participant, with the same rules.
std::string permissions_xml(const std::string& participant, const std::string& not_before,
                            const std::string& not_after) {
  std::string grants;
  for (const auto vendor : kIdentityVendors) {
    grants += R"(
    <grant name=")" +
              participant + "." + std::string(transport::to_string(vendor)) + R"(">
      <subject_name>)" +
              transport::identity_subject_rfc2253(participant, vendor,
                                                  transport::identity_nonce(participant, vendor)) +
              R"(</subject_name>
      <validity><not_before>)" +
              not_before + "</not_before><not_after>" + not_after + R"(</not_after></validity>
      <allow_rule>
        )" + domains_xml() +
              "\n        " + rules_xml(participant) + R"(
      </allow_rule>
      <default>DENY</default>
    </grant>)";
  }
  return std::string(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>)") +
         grants + R"(
  </permissions>
</dds>
)";
}

std::vector<std::string> init_security(const FarmScenario& scenario, const SecurityInitOptions& o) {
  const fs::path& dir = o.dir;
  if (o.observers < 0 || o.observers > 64)
    throw core::ConfigError("command line", "--observers",
                            "0..64, got " + std::to_string(o.observers));
  if (o.valid_days < 1)
    throw core::ConfigError("command line", "--valid-days",
                            "at least 1, got " + std::to_string(o.valid_days));
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    throw core::ConfigError(dir.string(), "security init",
                            "a new or empty folder (it holds files already: init never "
                            "overwrites keys)");
  make_dir(dir, 0755);
  const fs::path ca = dir / "ca";
  const fs::path priv = dir / "ca-private";
  make_dir(ca, 0755);
  make_dir(priv, 0700);
  write_file(priv / "README",
             "These are the private keys of the identity CA and the permissions CA of this "
             "run's DDS Security.\nKEEP THEM OFFLINE: copy this folder to offline storage and "
             "delete it here; whoever has them can make any participant.\nNo participant needs "
             "them to run: each one needs only DIR/ca/, DIR/governance.p7s and its own folder.\n",
             0600);
  const fs::path config = priv / "openssl.cnf";
  write_file(config, kOpensslConfig, 0600);
  const std::string days = std::to_string(o.valid_days);

  // The two CAs.
  for (const std::string name : {"identity_ca", "permissions_ca"}) {
    const fs::path key = priv / (name + ".key");
    new_key(key);
    const std::string cn = name == "identity_ca" ? "farmsim identity CA" : "farmsim permissions CA";
    run_openssl({"req", "-x509", "-new", "-key", key.string(), "-sha256", "-days", days, "-subj",
                 "/O=farmsim/CN=" + cn, "-config", config.string(), "-extensions", "v3_ca",
                 "-set_serial", serial(), "-out", (ca / (name + ".pem")).string()});
  }
  const fs::path identity_ca = ca / "identity_ca.pem";
  const fs::path permissions_ca = ca / "permissions_ca.pem";
  const fs::path identity_key = priv / "identity_ca.key";
  const fs::path permissions_key = priv / "permissions_ca.key";
  const auto sign = [&](const fs::path& in, const fs::path& out) {
    run_openssl({"smime", "-sign", "-text", "-in", in.string(), "-out", out.string(), "-signer",
                 permissions_ca.string(), "-inkey", permissions_key.string()});
  };

  write_file(dir / "governance.xml", governance_xml(o.protection, o.mixed_vendors), 0644);
  sign(dir / "governance.xml", dir / "governance.p7s");

  const auto now = std::chrono::system_clock::now();
  const std::string not_before = utc_text(now - std::chrono::hours(1));
  const std::string not_after = utc_text(now + std::chrono::hours(24) * o.valid_days);
  const std::vector<std::string> participants = security_participants(scenario, o.observers);
  for (const auto& p : participants) {
    const fs::path folder = dir / p;
    make_dir(folder, 0700);
    new_key(folder / "key.pem");
    // Both identities share the key. The certificate of each must land in its vendor's half
    // of the GUIDs: it does unless this OpenSSL encodes the subject otherwise than
    // transport::identity_nonce assumes, which the roster's check would then refuse too.
    for (const auto vendor : kIdentityVendors) {
      const std::string v(transport::to_string(vendor));
      const fs::path cert = folder / ("cert_" + v + ".pem");
      const fs::path csr = folder / ("cert_" + v + ".csr");
      run_openssl({"req", "-new", "-key", (folder / "key.pem").string(), "-subj",
                   transport::identity_subject_arg(p, vendor, transport::identity_nonce(p, vendor)),
                   "-config", config.string(), "-out", csr.string()});
      run_openssl({"x509", "-req", "-in", csr.string(), "-CA", identity_ca.string(), "-CAkey",
                   identity_key.string(), "-set_serial", serial(), "-days", days, "-sha256",
                   "-extfile", config.string(), "-extensions", "v3_leaf", "-out", cert.string()});
      fs::remove(csr, ec);
      if (transport::in_upper_guid_half(cert) != (vendor == transport::Vendor::kFast))
        throw core::ConfigError(cert.string(), "security init",
                                "a subject in the " + v +
                                    " half of the GUIDs; this OpenSSL encodes the subject "
                                    "otherwise than farmsim expects");
    }
    write_file(folder / "permissions.xml", permissions_xml(p, not_before, not_after), 0644);
    sign(folder / "permissions.xml", folder / "permissions.p7s");
  }
  return participants;
}

}  // namespace farm::sim
