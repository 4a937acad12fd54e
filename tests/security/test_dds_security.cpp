// DDS Security on both vendors (docs/security.md, "DDS Security"): a secured run computes the
// same output bit for bit as a plain one (Cyclone, Fast DDS and mixed: the Cyclone identities
// begin every mixed handshake); a participant without a certificate gets no data; an agent's
// certificate cannot make a writer for another turbine, an observer's none at all; bad security
// files (permissions signed by another CA, an expired certificate, a certificate of another CA)
// fail the run at start, exit 2, naming the participant, with nothing left running.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <openssl/pem.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <signal.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <sstream>
#include <thread>

#include "farmsim/lib/security/security_init.h"
#include "process_harness.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/domain_lease.h"
#include "transport/lockstep/participant.h"
#include "transport/lockstep/roster.h"
#include "transport/security/identity.h"

namespace fs = std::filesystem;
using farm::test::ChildRun;
using farm::transport::Bus;
using farm::transport::BusOptions;
using farm::transport::Topic;
using farm::transport::TurbineMeasurement;
using farm::transport::Vendor;

namespace {

fs::path scenario() {
  return farm::test::config("scenarios/farm_row3_quick.yaml");
}

fs::path work_dir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("farm_security_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Ten DTU 10 MW on a 2 x 5 grid for 10 s: thirteen processes, whose start is the test.
fs::path ten_turbine_scenario() {
  static const fs::path path = [] {
    const fs::path farm = work_dir() / "grid10.yaml";
    farm::test::write_file(farm,
                           "name: grid10\n"
                           "description: 2 x 5 DTU 10 MW at 5 D\n"
                           "turbine_library: " +
                               farm::test::config("turbines").string() +
                               "\ngrid: {type: dtu10mw, rows: 2, columns: 5, spacing_x_d: "
                               "5.0, spacing_y_d: 5.0, origin_x_m: 0.0, origin_y_m: 0.0}\n"
                               "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, "
                               "turbulence_intensity: 0.06, shear_exponent: 0.0, "
                               "reference_height_m: -1, air_density_kg_m3: 1.225}\n"
                               "wake: {velocity_model: gauss, rotor_points: 3}\n");
    const fs::path scenario = work_dir() / "grid10_10s.yaml";
    farm::test::write_file(
        scenario, "name: grid10_10s\ndescription: 10 turbines, 10 s\nfarm: " + farm.string() +
                      "\ncontroller: " + farm::test::config("controllers/dtu10mw.yaml").string() +
                      "\nduration_s: 10\ncontrol_step_s: 0.05\noutput_every: "
                      "2\nseed: 1\nwind: {speed_m_s: 9.0, direction_deg: "
                      "270.0}\n");
    return scenario;
  }();
  return path;
}

// One security folder for the whole suite (plant, farm_controller, recorder, agent_1..3,
// observer_1), the same for both vendors (--mixed-vendors), one of another CA, and one for the
// ten-turbine scenario.
fs::path make_security(const std::string& name, const fs::path& of_scenario = scenario(),
                       bool mixed_vendors = false) {
  const fs::path dir = work_dir() / name;
  if (fs::exists(dir / "governance.p7s")) return dir;
  farm::sim::SecurityInitOptions o;
  o.dir = dir;
  o.observers = 1;
  o.mixed_vendors = mixed_vendors;
  farm::sim::init_security(farm::sim::load_farm_scenario(of_scenario), o);
  return dir;
}
fs::path security() {
  return make_security("security");
}
fs::path mixed_vendor_security() {
  return make_security("security_mixed", scenario(), true);
}
fs::path other_ca_security() {
  return make_security("other_ca");
}

// A copy of the suite's folder to spoil.
fs::path copy_of_security(const std::string& name) {
  const fs::path dir = work_dir() / name;
  fs::remove_all(dir);
  fs::copy(security(), dir, fs::copy_options::recursive);
  return dir;
}

struct RunOutcome {
  int exit_code = -1;
  std::string output;
  std::string hash;
};

RunOutcome run_farmsim(const std::string& name, std::vector<std::string> extra,
                       const fs::path& of_scenario = scenario()) {
  const fs::path out = work_dir() / ("run_" + name);
  std::vector<std::string> argv = {
      FARMSIM_EXE, "run",        of_scenario.string(),
      "--out",     out.string(), "--no-plots",
      "--quiet",   "--run-id",   "sec-" + name + "-" + std::to_string(::getpid())};
  argv.insert(argv.end(), extra.begin(), extra.end());
  ChildRun child(argv, out.string() + ".out");
  RunOutcome r;
  r.exit_code = child.wait();
  r.output = child.output();
  if (fs::exists(out / "manifest.json"))
    r.hash = farm::test::read_json(out / "manifest.json")["output_hash"].get<std::string>();
  return r;
}

std::string plain_hash() {
  static const std::string hash = [] {
    const RunOutcome r = run_farmsim("plain", {"--dds", "cyclone"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.hash;
  }();
  return hash;
}

BusOptions secured(Vendor vendor, int domain, const std::string& participant,
                   std::vector<std::uint16_t> turbines) {
  BusOptions o;
  o.vendor = vendor;
  o.domain_id = domain;
  o.participant_name = participant;
  o.turbines = std::move(turbines);
  if (!participant.empty()) o.security = farm::transport::security_files(security(), participant);
  return o;
}

// Runs `body` in a child process (its own DDS domain state); returns its pid.
int in_child(const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int rc = 3;
    try {
      rc = body();
    } catch (...) {
      rc = 4;
    }
    ::_exit(rc);
  }
  return pid;
}

int wait_child(int pid) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// A participant with `participant`'s files that announces itself as turbine 1's agent of run
// `run_id` every 100 ms for 5 min at most, once `go` (if not -1) has a byte; it writes a byte to
// `made` (if not -1) once its bus is made.
int announce_as_agent_1(Vendor vendor, int domain, const std::string& participant,
                        std::uint16_t own_turbine, const std::string& run_id, int go, int made) {
  namespace tr = farm::transport;
  char c = 0;
  if (go >= 0 && ::read(go, &c, 1) != 1) return 5;
  auto bus = tr::make_bus(secured(vendor, domain, participant, {own_turbine}));
  bus->advertise(tr::Topic::kAnnounce);
  if (made >= 0 && ::write(made, "m", 1) != 1) return 6;
  tr::Announce a;
  a.role = tr::Role::kAgent;
  a.turbine_id = 1;
  a.state = tr::ParticipantState::kJoining;
  a.protocol_version = tr::lockstep::kProtocolVersion;
  a.vendor = std::string(tr::to_string(vendor));
  a.pid = static_cast<std::uint32_t>(::getpid());
  a.run_id = run_id;
  for (int i = 0; i < 3000; ++i) {  // killed when the test has its answer
    bus->publish(a);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

// Kills and reaps the children it holds when it goes.
struct Reap {
  std::vector<int> pids;
  ~Reap() {
    for (int pid : pids) ::kill(pid, SIGKILL);
    for (int pid : pids) wait_child(pid);
  }
};

class SecuredBus : public ::testing::TestWithParam<Vendor> {};

// The plant publishes turbine 1's measurement; a reader without a certificate never matches it
// nor gets a sample, while agent 1's reader gets it (so the test can fail).
TEST_P(SecuredBus, UnauthenticatedReaderGetsNothing) {
  security();
  auto lease = farm::transport::DomainLease::acquire(farm::transport::kTestDomainFirst,
                                                     farm::transport::kTestDomainLast, ::getpid());
  const int domain = lease.id();
  const Vendor vendor = GetParam();
  const auto reader = [=](const std::string& participant, bool expect_data) {
    return [=] {
      auto bus = farm::transport::make_bus(secured(vendor, domain, participant, {1}));
      bus->subscribe(Topic::kTurbineMeasurement);
      const auto end =
          std::chrono::steady_clock::now() + std::chrono::seconds(expect_data ? 60 : 10);
      std::size_t got = 0;
      while (std::chrono::steady_clock::now() < end && got == 0) {
        bus->wait(std::chrono::milliseconds(200));
        got += bus->take<TurbineMeasurement>().size();
      }
      const bool matched = bus->matched_writers(Topic::kTurbineMeasurement) > 0;
      if (expect_data) return got > 0 ? 0 : 1;
      return got == 0 && !matched ? 0 : 2;
    };
  };
  const int outsider = in_child(reader("", false));
  const int agent = in_child(reader("agent_1", true));
  int outsider_rc = -1, agent_rc = -1;
  {
    auto plant = farm::transport::make_bus(secured(vendor, domain, "plant", {1, 2, 3}));
    plant->advertise(Topic::kTurbineMeasurement);
    std::thread publisher;
    std::atomic<bool> stop{false};
    publisher = std::thread([&] {
      for (std::int64_t k = 0; !stop; ++k) {
        TurbineMeasurement m;
        m.turbine_id = 1;
        m.step = k;
        plant->publish(m);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    outsider_rc = wait_child(outsider);
    agent_rc = wait_child(agent);
    stop = true;
    publisher.join();
  }
  EXPECT_EQ(outsider_rc, 0) << "the reader without a certificate matched or got a sample";
  EXPECT_EQ(agent_rc, 0) << "agent 1's secured reader got no measurement";
}

// Agent 2's permissions name partition farm.turbine.2 only: a writer of turbine 1's command (or
// status) is refused by access control, its own is not; an observer may write no data at all.
TEST_P(SecuredBus, AccessControlRefusesAnotherTurbinesWriter) {
  auto lease = farm::transport::DomainLease::acquire(farm::transport::kTestDomainFirst,
                                                     farm::transport::kTestDomainLast, ::getpid());
  const Vendor vendor = GetParam();
  {
    auto own = farm::transport::make_bus(secured(vendor, lease.id(), "agent_2", {2}));
    EXPECT_NO_THROW(own->advertise(Topic::kTurbineCommand));
    EXPECT_NO_THROW(own->advertise(Topic::kTurbineStatus));
    EXPECT_NO_THROW(own->subscribe(Topic::kTurbineMeasurement));
  }
  {
    auto other = farm::transport::make_bus(secured(vendor, lease.id(), "agent_2", {1}));
    EXPECT_THROW(other->advertise(Topic::kTurbineCommand), std::runtime_error);
    EXPECT_THROW(other->advertise(Topic::kTurbineStatus), std::runtime_error);
    EXPECT_THROW(other->subscribe(Topic::kTurbineMeasurement), std::runtime_error);
  }
  {
    auto observer = farm::transport::make_bus(secured(vendor, lease.id(), "observer_1", {}));
    EXPECT_NO_THROW(observer->subscribe(Topic::kPlantRecord));
    EXPECT_THROW(observer->advertise(Topic::kTurbineCommand), std::runtime_error);
    EXPECT_THROW(observer->advertise(Topic::kStart), std::runtime_error);
  }
}

// Both vendors derive a secured participant's GUID from its certificate's subject, so the GUID
// says which identity a participant has: agent 1's, and not agent 2's.
TEST_P(SecuredBus, GuidDerivesFromTheIdentity) {
  auto lease = farm::transport::DomainLease::acquire(farm::transport::kTestDomainFirst,
                                                     farm::transport::kTestDomainLast, ::getpid());
  const Vendor vendor = GetParam();
  auto bus = farm::transport::make_bus(secured(vendor, lease.id(), "agent_1", {1}));
  const farm::transport::ParticipantId guid = bus->local_participant();
  const auto head = farm::transport::identity_guid_head("agent_1", vendor);
  EXPECT_TRUE(std::equal(head.begin(), head.end(), guid.begin()))
      << farm::transport::to_string(guid);
  EXPECT_TRUE(farm::transport::guid_names_identity(guid, "agent_1"));
  EXPECT_FALSE(farm::transport::guid_names_identity(guid, "agent_2"));
  EXPECT_FALSE(farm::transport::guid_names_identity(guid, "plant"));
}

// A participant with agent 2's certificate announces itself as turbine 1's agent before the
// genuine agent 1 does. The plant's roster refuses it the role (counted, logged with its GUID and
// the identity it lacks) and gives the role to agent 1 once that one announces; without the
// identity check the first announcement would have taken the role.
TEST_P(SecuredBus, ARoleIsTakenOnlyByTheIdentityThatNamesIt) {
  namespace tr = farm::transport;
  security();
  auto lease = tr::DomainLease::acquire(tr::kTestDomainFirst, tr::kTestDomainLast, ::getpid());
  const int domain = lease.id();
  const Vendor vendor = GetParam();
  const std::string run_id = "impostor-" + std::to_string(::getpid());
  const auto announcer = [=](const std::string& participant, std::uint16_t own, int go) {
    return [=] { return announce_as_agent_1(vendor, domain, participant, own, run_id, go, -1); };
  };
  int go[2];
  ASSERT_EQ(::pipe(go), 0);
  const int impostor = in_child(announcer("agent_2", 2, -1));
  const int genuine = in_child(announcer("agent_1", 1, go[0]));
  ::close(go[0]);
  const Reap reap{{impostor, genuine}};

  std::ostringstream log;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  spdlog::default_logger()->sinks().push_back(sink);
  struct Unsink {
    ~Unsink() { spdlog::default_logger()->sinks().pop_back(); }
  } unsink;

  auto plant = tr::make_bus(secured(vendor, domain, "plant", {1, 2, 3}));
  plant->subscribe(tr::Topic::kAnnounce);
  tr::lockstep::RejectionCounts counts;
  tr::lockstep::Roster roster("plant", run_id, *plant, counts);
  std::optional<tr::WriterId> impostor_writer, genuine_writer;
  const tr::lockstep::RoleKey agent1{tr::Role::kAgent, 1};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  std::vector<tr::Received<tr::Announce>> announces;
  while (std::chrono::steady_clock::now() < deadline && !roster.holder(agent1)) {
    plant->wait(std::chrono::milliseconds(100));
    announces.clear();
    plant->take_received_into(announces);
    for (const auto& r : announces) {
      const bool from_impostor = static_cast<int>(r.sample.pid) == impostor;
      if (from_impostor && !impostor_writer) {
        impostor_writer = r.writer;
        ASSERT_EQ(::write(go[1], "g", 1), 1);  // now the genuine agent may announce itself
      }
      if (static_cast<int>(r.sample.pid) == genuine) genuine_writer = r.writer;
      roster.offer(r);
    }
  }
  ::close(go[1]);
  ASSERT_TRUE(impostor_writer) << "the impostor's Announce never arrived";
  ASSERT_TRUE(roster.holder(agent1)) << "no one took turbine 1's agent role";
  ASSERT_TRUE(genuine_writer);
  EXPECT_EQ(*roster.holder(agent1), genuine_writer->participant);
  EXPECT_GE(counts.foreign_writer, 1u);
  EXPECT_TRUE(roster.check(agent1, *impostor_writer).has_value());
  EXPECT_FALSE(roster.check(agent1, *genuine_writer).has_value());
  const std::string text = log.str();
  EXPECT_NE(text.find("rejected Announce of agent of turbine 1 from participant " +
                      tr::to_string(impostor_writer->participant)),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("its certificate is not agent_1's"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecuredBus, ::testing::Values(Vendor::kCyclone, Vendor::kFast),
                         [](const auto& info) {
                           return std::string(farm::transport::to_string(info.param));
                         });

struct VendorMix {
  std::string name;
  std::vector<std::string> options;
  bool both_vendors = false;  // with the --mixed-vendors folder
};

void PrintTo(const VendorMix& mix, std::ostream* os) {
  *os << mix.name;
}

class SecuredRun : public ::testing::TestWithParam<VendorMix> {};

// The same output_hash as the plain run: security changes what is on the wire, never the results.
TEST_P(SecuredRun, BitIdenticalToPlain) {
  const std::string plain = plain_hash();
  ASSERT_FALSE(plain.empty());
  std::vector<std::string> options = GetParam().options;
  const fs::path dir = GetParam().both_vendors ? mixed_vendor_security() : security();
  options.insert(options.end(), {"--secure", "--security", dir.string()});
  const RunOutcome r = run_farmsim("secured_" + GetParam().name, options);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.hash, plain);
}

// Mixed: processes alternate between the vendors. The plant on Fast DDS among Cyclone processes:
// with one subject per participant (CN=<participant>,O=farmsim) the plant's GUID was the
// smallest of the suite's, so it began the handshake with every Cyclone process, and Cyclone 0.10
// cannot decode Fast DDS 2.9.1's DH+MODP key: that run never started.
INSTANTIATE_TEST_SUITE_P(
    Vendors, SecuredRun,
    ::testing::Values(VendorMix{"cyclone", {"--dds", "cyclone"}},
                      VendorMix{"fast", {"--dds", "fast"}},
                      VendorMix{"mixed", {"--dds", "mixed"}, true},
                      VendorMix{"fast_plant", {"--dds", "cyclone", "--dds-plant", "fast"}, true}),
    [](const auto& info) { return info.param.name; });

// A whole secured run with an admitted participant (agent 2's certificate) that announced itself
// as turbine 1's agent before the run's processes started: each process that hears it refuses it
// the role and logs why, the genuine agent 1 takes the role, and the run gives the plain hash.
// (A plain roster would have given the role to the first announcement, and the run would have
// waited for the impostor's READY until it timed out.)
TEST(SecuredRun, AnAdmittedParticipantCannotTakeAnotherRole) {
  const std::string plain = plain_hash();
  ASSERT_FALSE(plain.empty());
  const fs::path dir = security();
  auto lease = farm::transport::DomainLease::acquire(farm::transport::kTestDomainFirst,
                                                     farm::transport::kTestDomainLast, ::getpid());
  const std::string name = "impostor_run";
  const std::string run_id = "sec-" + name + "-" + std::to_string(::getpid());
  int made[2];
  ASSERT_EQ(::pipe(made), 0);
  const int impostor = in_child([&] {
    return announce_as_agent_1(Vendor::kCyclone, lease.id(), "agent_2", 2, run_id, -1, made[1]);
  });
  const Reap reap{{impostor}};
  ::close(made[1]);
  char c = 0;
  ASSERT_EQ(::read(made[0], &c, 1), 1) << "the impostor could not make its bus";
  ::close(made[0]);
  const RunOutcome r =
      run_farmsim(name, {"--dds", "cyclone", "--domain", std::to_string(lease.id()), "--secure",
                         "--security", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.hash, plain);
  const fs::path logs = work_dir() / ("run_" + name) / "logs";
  const std::string plant = farm::test::read_file(logs / "plant.log");
  EXPECT_NE(plant.find("rejected Announce of agent of turbine 1 from participant"),
            std::string::npos)
      << plant;
  EXPECT_NE(plant.find("its certificate is not agent_1's"), std::string::npos) << plant;
}

// Mixed vendors at ten turbines: seven Cyclone and six Fast DDS processes, so 42 mixed
// handshakes at once on two cores, with the folder made for both vendors. (With each RTPS
// message protected, 9 of 15 such runs never started: docs/security.md, "Vendors".)
TEST(SecuredRunTenTurbines, MixedVendorsStartAndGiveThePlainHash) {
  const fs::path scenario10 = ten_turbine_scenario();
  const RunOutcome plain = run_farmsim("plain10", {"--dds", "cyclone"}, scenario10);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const fs::path dir = make_security("security10", scenario10, true);
  const RunOutcome mixed = run_farmsim(
      "mixed10", {"--dds", "mixed", "--secure", "--security", dir.string()}, scenario10);
  ASSERT_EQ(mixed.exit_code, 0) << mixed.output;
  EXPECT_EQ(mixed.hash, plain.hash);
}

// A farm of both vendors with a folder made for one (each RTPS message protected) fails at start,
// exit 2, naming the governance, the key and the fix, before any process starts; the folder made
// for both protects each submessage instead.
TEST(SecuredRun, BothVendorsRefuseAGovernanceWithRtpsProtection) {
  const RunOutcome r = run_farmsim(
      "mixed_one_vendor_files",
      {"--dds", "cyclone", "--dds-plant", "fast", "--secure", "--security", security().string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("governance.p7s: rtps_protection_kind: NONE for a farm of both"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("farmsim security init --mixed-vendors"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started:"), std::string::npos) << r.output;
  const std::string one = farm::test::read_file(security() / "governance.xml");
  EXPECT_NE(one.find("<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"), std::string::npos);
  EXPECT_NE(one.find("<metadata_protection_kind>NONE</metadata_protection_kind>"),
            std::string::npos);
  const std::string both = farm::test::read_file(mixed_vendor_security() / "governance.xml");
  EXPECT_NE(both.find("<rtps_protection_kind>NONE</rtps_protection_kind>"), std::string::npos);
  EXPECT_NE(both.find("<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"),
            std::string::npos);
  EXPECT_NE(both.find("<data_protection_kind>NONE</data_protection_kind>"), std::string::npos);
}

std::unique_ptr<X509, decltype(&X509_free)> read_certificate(const fs::path& file) {
  std::unique_ptr<BIO, decltype(&BIO_free)> bio(BIO_new_file(file.c_str(), "r"), BIO_free);
  std::unique_ptr<X509, decltype(&X509_free)> cert(
      bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr, X509_free);
  if (!cert) ADD_FAILURE() << "not a certificate: " << file;
  return cert;
}

// A certificate's subject as RFC 2253 text (what a grant's <subject_name> holds).
std::string subject_rfc2253(const fs::path& certificate) {
  const auto cert = read_certificate(certificate);
  if (!cert) return {};
  std::unique_ptr<BIO, decltype(&BIO_free)> out(BIO_new(BIO_s_mem()), BIO_free);
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  char* text = nullptr;
  const long length = BIO_get_mem_data(out.get(), &text);
  return std::string(text, static_cast<std::size_t>(length));
}

// The adjusted participant GUID prefix that DDS Security 1.1 sec. 9.3.3 derives from an identity
// certificate: bit 0 set, then the first 47 bits of SHA-256 of the subject name's DER.
std::array<unsigned char, 6> adjusted_guid_prefix(const fs::path& certificate) {
  const auto cert = read_certificate(certificate);
  std::array<unsigned char, 6> prefix{};
  if (!cert) return prefix;
  unsigned char* der = nullptr;
  const int length = i2d_X509_NAME(X509_get_subject_name(cert.get()), &der);
  unsigned char md[SHA256_DIGEST_LENGTH];
  SHA256(der, static_cast<std::size_t>(length), md);
  OPENSSL_free(der);
  prefix[0] = static_cast<unsigned char>(0x80 | (md[0] >> 1));
  for (int i = 1; i < 6; ++i)
    prefix[i] = static_cast<unsigned char>((md[i - 1] << 7) | (md[i] >> 1));
  return prefix;
}

// Of two participants, the one with the smaller GUID begins the handshake (both vendors). Every
// Cyclone identity is below every Fast one, so a Cyclone participant begins every mixed pair.
TEST(SecurityFiles, CycloneIdentitiesAreBelowFastOnesSoCycloneBeginsEveryMixedHandshake) {
  std::array<unsigned char, 6> highest_cyclone{}, lowest_fast{};
  lowest_fast.fill(0xff);
  int participants = 0;
  for (const auto& e : fs::directory_iterator(security())) {
    if (!fs::exists(e.path() / "key.pem")) continue;
    ++participants;
    highest_cyclone =
        std::max(highest_cyclone, adjusted_guid_prefix(e.path() / "cert_cyclone.pem"));
    lowest_fast = std::min(lowest_fast, adjusted_guid_prefix(e.path() / "cert_fast.pem"));
    // One grant per identity, each naming its certificate's subject.
    const std::string xml = farm::test::read_file(e.path() / "permissions.xml");
    for (const char* vendor : {"cyclone", "fast"}) {
      EXPECT_NE(xml.find("<grant name=\"" + e.path().filename().string() + "." + vendor + "\">"),
                std::string::npos)
          << e.path() << " " << vendor;
    }
  }
  EXPECT_EQ(participants, 7);  // plant, farm_controller, recorder, agent_1..3, observer_1
  EXPECT_LT(highest_cyclone, lowest_fast);
}

// Every certificate of the folder is its participant's identity (transport/security/identity.h):
// the GUID its subject gives is the one the rosters expect of that participant.
TEST(SecurityFiles, EachCertificateIsItsParticipantsIdentity) {
  int participants = 0;
  for (const auto& e : fs::directory_iterator(security())) {
    if (!fs::exists(e.path() / "key.pem")) continue;
    ++participants;
    const std::string name = e.path().filename().string();
    for (const Vendor vendor : {Vendor::kCyclone, Vendor::kFast}) {
      const auto from_cert = adjusted_guid_prefix(
          e.path() / ("cert_" + std::string(farm::transport::to_string(vendor)) + ".pem"));
      const auto expected = farm::transport::identity_guid_head(name, vendor);
      EXPECT_TRUE(std::equal(expected.begin(), expected.end(), from_cert.begin()))
          << name << " " << farm::transport::to_string(vendor);
    }
  }
  EXPECT_EQ(participants, 7);
}

// A bad file fails the run before anything starts: exit 2, the participant and the file named,
// no process of the run left.
void expect_refused(const std::string& name, const fs::path& dir, const std::string& what) {
  const std::string run_id = "sec-" + name + "-" + std::to_string(::getpid());
  const RunOutcome r =
      run_farmsim(name, {"--dds", "cyclone", "--secure", "--security", dir.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("security participant 'agent_2'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  EXPECT_TRUE(farm::test::processes_with(run_id).empty());
  // The service's own check says the same (an agent started by hand).
  ChildRun agent({std::string(SERVICE_DIR) + "/turbine_agent", "--scenario", scenario().string(),
                  "--turbine-id", "2", "--secure", "--security", dir.string(), "--domain", "1"},
                 work_dir() / (name + ".agent.out"));
  EXPECT_EQ(agent.wait(std::chrono::seconds(60)), 2) << agent.output();
  EXPECT_NE(agent.output().find("security participant 'agent_2'"), std::string::npos)
      << agent.output();
}

TEST(SecurityFiles, PermissionsSignedByAnotherCaAreRefused) {
  const fs::path dir = copy_of_security("forged_permissions");
  fs::copy_file(other_ca_security() / "agent_2" / "permissions.p7s",
                dir / "agent_2" / "permissions.p7s", fs::copy_options::overwrite_existing);
  expect_refused("forged_permissions", dir, "is not signed by the permissions CA");
}

TEST(SecurityFiles, ExpiredCertificateIsRefused) {
  const fs::path dir = copy_of_security("expired");
  const fs::path a = dir / "agent_2";
  farm::sim::run_openssl({"req", "-new", "-key", (a / "key.pem").string(), "-subj",
                          "/O=farmsim/OU=cyclone.0/CN=agent_2", "-config",
                          (dir / "ca-private" / "openssl.cnf").string(), "-out",
                          (a / "cert.csr").string()});
  farm::sim::run_openssl({"x509", "-req", "-in", (a / "cert.csr").string(), "-CA",
                          (dir / "ca" / "identity_ca.pem").string(), "-CAkey",
                          (dir / "ca-private" / "identity_ca.key").string(), "-set_serial", "7",
                          "-days", "0", "-out", (a / "cert_cyclone.pem").string()});
  std::this_thread::sleep_for(std::chrono::seconds(2));  // -days 0: expired a second later
  expect_refused("expired", dir, "certificate has expired");
}

TEST(SecurityFiles, CertificateOfAnotherCaIsRefused) {
  const fs::path dir = copy_of_security("other_ca_cert");
  for (const char* f : {"cert_cyclone.pem", "cert_fast.pem", "key.pem"})
    fs::copy_file(other_ca_security() / "agent_2" / f, dir / "agent_2" / f,
                  fs::copy_options::overwrite_existing);
  expect_refused("other_ca_cert", dir, "does not verify against the identity CA");
}

// An identity in the other vendor's half is refused at start, naming the file.
TEST(SecurityFiles, AnIdentityInTheOtherVendorsHalfIsRefused) {
  const fs::path dir = copy_of_security("swapped");
  fs::copy_file(dir / "agent_2" / "cert_fast.pem", dir / "agent_2" / "cert_cyclone.pem",
                fs::copy_options::overwrite_existing);
  expect_refused("swapped", dir, "half of the GUIDs");
}

// A certificate of another participant (another agent's folder copied in) is refused at start.
TEST(SecurityFiles, AnotherParticipantsCertificateIsRefused) {
  const fs::path dir = copy_of_security("another_identity");
  for (const char* f : {"cert_cyclone.pem", "cert_fast.pem", "key.pem", "permissions.p7s"})
    fs::copy_file(dir / "agent_1" / f, dir / "agent_2" / f, fs::copy_options::overwrite_existing);
  expect_refused("another_identity", dir, "is not the identity of 'agent_2'");
}

TEST(SecurityFiles, InitLaysOutPrivateKeysPrivately) {
  const fs::path dir = security();
  EXPECT_TRUE(fs::exists(dir / "ca" / "identity_ca.pem"));
  EXPECT_TRUE(fs::exists(dir / "ca" / "permissions_ca.pem"));
  for (const auto& e : fs::directory_iterator(dir / "ca"))
    EXPECT_EQ(e.path().extension(), ".pem") << e.path();  // no key in the CA certs' folder
  EXPECT_EQ(fs::status(dir / "ca-private").permissions() & fs::perms::all, fs::perms::owner_all);
  for (const char* p : {"plant", "farm_controller", "recorder", "agent_1", "agent_3", "observer_1"})
    EXPECT_EQ(fs::status(dir / p / "key.pem").permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write)
        << p;
  EXPECT_NE(farm::test::read_file(dir / "ca-private" / "README").find("OFFLINE"),
            std::string::npos);
  // The plant's grants name the subjects of its two certificates, as OpenSSL prints them.
  const std::string plant = farm::test::read_file(dir / "plant" / "permissions.xml");
  for (const char* cert : {"cert_cyclone.pem", "cert_fast.pem"}) {
    const std::string subject = subject_rfc2253(dir / "plant" / cert);
    EXPECT_EQ(subject.rfind("CN=plant,OU=", 0), 0u) << subject;
    EXPECT_NE(plant.find("<subject_name>" + subject + "</subject_name>"), std::string::npos)
        << subject;
  }
  const std::string agent = farm::test::read_file(dir / "agent_3" / "permissions.xml");
  EXPECT_NE(agent.find("<partition>farm.turbine.3</partition>"), std::string::npos);
  EXPECT_EQ(agent.find("farm.turbine.*"), std::string::npos);
}

// The suite's folder goes when the suite ends.
class RemoveWorkDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(work_dir(), ec);
  }
};
const auto* const kRemoveWorkDir = ::testing::AddGlobalTestEnvironment(new RemoveWorkDir);

}  // namespace
