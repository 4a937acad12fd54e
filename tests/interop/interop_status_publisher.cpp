// interop_status_publisher: a stand-in for a co-simulation run, the test peer of
// farm_status_client (tests/interop/CMakeLists.txt, run_interop_test.py).
//
//   interop_status_publisher --domain D --turbines N --steps K [--start-step S] [--dt-s DT]
//       [--run-id ID] [--results DIR --output-every E] [--stop-reason CODE]
//       [--skip T:STEP]... [--duplicate T:STEP]... [--swap T:STEP]... [--nan T:STEP]...
//       [--foreign-turbine ID] [--timeout-s 60]
//
// Built, like the client, from idl/farm.idl alone, but with the other vendor: Cyclone DDS 0.10's
// C API and its own idlc run. So a passing test shows that the two vendors' bindings of farm.idl
// agree on the wire (type names, XCDR1 layout, keys, QoS), not just that Fast DDS talks to itself.
// It plays the conductor and N turbine agents, in one participant on the project's "loopback"
// network (127.0.0.1 only, no multicast, unicast peer 127.0.0.1, participant indices 0..31; plus
// no ephemeral receive socket, see loopback_config()):
//  1. creates N farm/TurbineStatus writers (one per agent: RELIABLE, VOLATILE, KEEP_ALL), the
//     farm/Start and farm/Stop writers (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1) and a farm/Announce
//     reader (RELIABLE, TRANSIENT_LOCAL, KEEP_ALL);
//  2. waits, as a conductor started with --observers 1 does, for the observer's Announce and
//     checks it field by field (ROLE_OBSERVER, turbine 0, step 0, STATE_READY, protocol 1, vendor
//     "fast", a pid, run_id "", scenario_hash 0);
//  3. waits until every TurbineStatus writer has matched a reader (what an agent must do before
//     it announces READY: a volatile sample written before the match is lost), and the Start and
//     Stop writers too (what a conductor must do before Start: it waits for acknowledgements at
//     the end, and a writer that has not matched a reader has none to wait for);
//  4. publishes Start {run_id, S, K, N, dt, 1}, then for steps S..S+K one TurbineStatus per
//     turbine (deterministic values: turbine 1 power tracking with u = 0 and no thrust limit
//     (+inf), the others thrust tracking part of the time with a finite limit), then Stop {run_id,
//     S+K, CODE, reason};
//  5. waits until the readers acknowledged everything, deletes its entities and exits 0.
// Faults to inject, per turbine T and step STEP: --skip (not sent), --duplicate (sent twice),
// --swap (STEP+1 sent before STEP), --nan (wind_estimate_m_s = NaN); --foreign-turbine ID sends
// one extra sample for turbine ID at step S.
// --results DIR writes what a run's results folder holds for these statuses (the faults are not
// in it: it is the truth): turbine_NN.csv every E-th step, columns Time_s, GenPwr_kW, PwrRef_kW,
// PwrDem_kW, PwrAvail_kW, u_kW, ThrustEst_kN, WindEst_m_s, Mode, Greedy, Region and, for
// turbines with a finite limit, ThrustLim_kN, with %.10g as farmsim writes them; manifest.json
// and summary.json with control_step_s.
// Exit status: 0 published everything and it was acknowledged; 1 an error (timeout, wrong
// Announce, DDS failure), on stderr; 2 bad command line.
#include <dds/dds.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "farm.h"

namespace {

constexpr const char* kProgram = "interop_status_publisher";
constexpr std::int32_t kMaxInstances = 65536;
constexpr std::int32_t kMaxSamplesPerInstance = 256;
constexpr std::int32_t kMaxSamples = kMaxInstances * kMaxSamplesPerInstance;
constexpr int kMaxParticipantIndex = 31;

using StepKey = std::pair<int, std::int64_t>;  // (turbine, step)

struct Options {
  int domain = -1;
  int turbines = 0;
  std::int64_t steps = -1;
  std::int64_t start_step = 0;
  double dt_s = 0.05;
  std::string run_id = "interop-test";
  std::string results;
  std::int64_t output_every = 1;
  int stop_reason = farm_STOP_COMPLETED;
  std::set<StepKey> skip, duplicate, swap, nan;
  int foreign_turbine = -1;
  double timeout_s = 60;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "%s: %s\nusage: %s --domain D --turbines N --steps K [--start-step S] [--dt-s DT] "
               "[--run-id ID] [--results DIR --output-every E] [--stop-reason CODE] "
               "[--skip|--duplicate|--swap|--nan T:STEP]... [--foreign-turbine ID] "
               "[--timeout-s S]\n",
               kProgram, problem.c_str(), kProgram);
  std::exit(2);
}

long long parse_int(const std::string& flag, const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0' || v < lo || v > hi) {
    usage(flag + " expects an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
          ", got '" + text + "'");
  }
  return v;
}

double parse_positive(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end == text.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0)) {
    usage(flag + " expects a positive number, got '" + text + "'");
  }
  return v;
}

StepKey parse_step_key(const std::string& flag, const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) usage(flag + " expects TURBINE:STEP, got '" + text + "'");
  return {static_cast<int>(parse_int(flag, text.substr(0, colon), 0, 65535)),
          parse_int(flag, text.substr(colon + 1), 0, std::numeric_limits<std::int64_t>::max())};
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage("option '" + flag + "' needs a value (or is unknown)");
    const std::string v = argv[++i];
    if (flag == "--domain") {
      o.domain = static_cast<int>(parse_int(flag, v, 0, 232));
    } else if (flag == "--turbines") {
      o.turbines = static_cast<int>(parse_int(flag, v, 1, 99));
    } else if (flag == "--steps") {
      o.steps = parse_int(flag, v, 0, 100000000);
    } else if (flag == "--start-step") {
      o.start_step = parse_int(flag, v, 0, 100000000);
    } else if (flag == "--dt-s") {
      o.dt_s = parse_positive(flag, v);
    } else if (flag == "--run-id") {
      if (v.size() > 64) usage("--run-id is longer than 64 bytes");
      o.run_id = v;
    } else if (flag == "--results") {
      o.results = v;
    } else if (flag == "--output-every") {
      o.output_every = parse_int(flag, v, 1, 1000000);
    } else if (flag == "--stop-reason") {
      o.stop_reason = static_cast<int>(parse_int(flag, v, 0, 255));
    } else if (flag == "--skip") {
      o.skip.insert(parse_step_key(flag, v));
    } else if (flag == "--duplicate") {
      o.duplicate.insert(parse_step_key(flag, v));
    } else if (flag == "--swap") {
      o.swap.insert(parse_step_key(flag, v));
    } else if (flag == "--nan") {
      o.nan.insert(parse_step_key(flag, v));
    } else if (flag == "--foreign-turbine") {
      o.foreign_turbine = static_cast<int>(parse_int(flag, v, 0, 65535));
    } else if (flag == "--timeout-s") {
      o.timeout_s = parse_positive(flag, v);
    } else {
      usage("unknown option '" + flag + "'");
    }
  }
  if (o.domain < 0) usage("--domain is required");
  if (o.turbines < 1) usage("--turbines is required");
  if (o.steps < 0) usage("--steps is required");
  return o;
}

// ---- the statuses -----------------------------------------------------------------------------

// Deterministic, with full-precision doubles (a lossy conversion anywhere shows up).
farm_TurbineStatus status_of(int turbine, std::int64_t step) {
  const double k = static_cast<double>(step);
  const double t = turbine;
  farm_TurbineStatus s{};
  s.turbine_id = static_cast<std::uint16_t>(turbine);
  s.step = step;
  s.power_reference_w = 3.0e6 + 2.5e5 * std::sin(0.013 * k + t);
  const bool thrust_tracking = turbine != 1 && (step / 50) % 2 == 1;
  s.u_w = turbine == 1 ? 0.0 : 1.0e4 * std::cos(0.021 * k + 0.5 * t);
  s.demanded_power_w = s.power_reference_w - s.u_w;
  s.power_w = s.demanded_power_w + 123.456789 * std::sin(0.7 * k + t);
  s.thrust_estimate_n = 3.5e5 + 2.0e4 * std::sin(0.011 * k + t);
  s.wind_estimate_m_s = 9.0 + 0.5 * std::sin(0.003 * k + t) / 3.0;
  s.thrust_limit_n = turbine == 1 ? std::numeric_limits<double>::infinity()
                                  : 4.0e5 + 1.0e3 * std::sin(0.002 * k + t);
  s.mode = thrust_tracking ? farm_MODE_THRUST_TRACKING : farm_MODE_POWER_TRACKING;
  s.greedy = turbine == 1;
  s.available_power_w = 3.2e6 + 1.0e5 * std::sin(0.005 * k + t) / 7.0;
  static constexpr double kRegions[] = {2.0, 2.5, 3.0};
  s.region = kRegions[(step / 37) % 3];
  return s;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + file.string());
  const bool ok = std::fputs(text.c_str(), f) >= 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("error writing " + file.string());
}

// What farmsim would write for these statuses (turbine_channels.cpp: x * 1e-3, %.10g).
void write_results(const Options& o) {
  const std::filesystem::path dir = o.results;
  std::filesystem::create_directories(dir);
  for (int turbine = 1; turbine <= o.turbines; ++turbine) {
    char name[32];
    std::snprintf(name, sizeof name, "turbine_%02d.csv", turbine);
    std::FILE* f = std::fopen((dir / name).c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + (dir / name).string());
    const bool with_limit = std::isfinite(status_of(turbine, o.start_step).thrust_limit_n);
    std::fputs(
        "Time_s,Wind_m_s,GenPwr_kW,PwrRef_kW,PwrDem_kW,PwrAvail_kW,u_kW,ThrustEst_kN,"
        "WindEst_m_s,Mode,Greedy,Region",
        f);
    std::fputs(with_limit ? ",ThrustLim_kN\n" : "\n", f);
    for (std::int64_t step = o.start_step; step <= o.start_step + o.steps; ++step) {
      if (step % o.output_every != 0) continue;
      const farm_TurbineStatus s = status_of(turbine, step);
      const double row[] = {static_cast<double>(step) * o.dt_s,
                            s.wind_estimate_m_s + 0.25,  // a channel the client does not have
                            s.power_w * 1e-3,
                            s.power_reference_w * 1e-3,
                            s.demanded_power_w * 1e-3,
                            s.available_power_w * 1e-3,
                            s.u_w * 1e-3,
                            s.thrust_estimate_n * 1e-3,
                            s.wind_estimate_m_s,
                            static_cast<double>(s.mode),
                            s.greedy ? 1.0 : 0.0,
                            s.region,
                            s.thrust_limit_n * 1e-3};
      const std::size_t n = with_limit ? std::size(row) : std::size(row) - 1;
      for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%s%.10g", i ? "," : "", row[i]);
      std::fputc('\n', f);
    }
    if (std::fclose(f) != 0) throw std::runtime_error("error writing " + (dir / name).string());
  }
  char dt[32];
  std::snprintf(dt, sizeof dt, "%.17g", o.dt_s);
  write_text(dir / "manifest.json", "{\n  \"control_step_s\": " + std::string(dt) +
                                        ",\n  \"steps\": " + std::to_string(o.steps) +
                                        ",\n  \"transport\": \"interop-test\",\n"
                                        "  \"complete\": true\n}\n");
  write_text(dir / "summary.json", "{\n  \"control_step_s\": " + std::string(dt) + "\n}\n");
}

// ---- DDS --------------------------------------------------------------------------------------

std::runtime_error dds_error(const std::string& what, dds_return_t rc) {
  return std::runtime_error("Cyclone DDS: " + what + " (" + dds_strretcode(rc) + ")");
}

dds_entity_t check(dds_entity_t e, const std::string& what) {
  if (e < 0) throw dds_error(what, e);
  return e;
}

// The project's "loopback" network for Cyclone (transport/detail/network.cpp, mirrored), plus
// ManySocketsMode none: by default Cyclone also receives on a socket with a kernel-chosen
// (ephemeral) port, and when that port happens to be another domain's well-known discovery port,
// a Fast DDS participant of that domain probing it discovers this one (neither vendor rejects the
// foreign domain id): concurrent tests would see each other. With it, this process receives on
// its own domain's well-known ports only.
std::string loopback_config() {
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface "
         "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Compatibility><ManySocketsMode>none</ManySocketsMode></"
         "Compatibility><Discovery><ParticipantIndex>auto</"
         "ParticipantIndex><MaxAutoParticipantIndex>" +
         std::to_string(kMaxParticipantIndex) +
         "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "</Domain></CycloneDDS>";
}

struct Qos {
  dds_qos_t* q = dds_create_qos();
  Qos() = default;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { dds_delete_qos(q); }
};

// farm.idl's QoS: per-step data VOLATILE + KEEP_ALL; run control TRANSIENT_LOCAL, writers
// KEEP_LAST 1, readers KEEP_ALL. All RELIABLE (10 s blocking), XCDR1, by reception.
void set_qos(Qos& qos, bool transient_local, bool writer) {
  dds_qos_t* q = qos.q;
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(q,
                      transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const bool keep_last = transient_local && writer;
  dds_qset_history(q, keep_last ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL, 1);
  dds_qset_resource_limits(q, kMaxSamples, kMaxInstances, kMaxSamplesPerInstance);
  dds_qset_destination_order(q, DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  if (writer) {
    dds_qset_writer_data_lifecycle(q, false);
    if (transient_local) {
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 1, kMaxSamples, kMaxInstances,
                                  kMaxSamplesPerInstance);
    }
  }
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
}

template <std::size_t N>
void copy_string(const std::string& from, char (&to)[N]) {
  static_assert(N == 65);
  std::snprintf(to, N, "%s", from.c_str());
}

class Publisher {
 public:
  explicit Publisher(const Options& o) : o_(o), deadline_(dds_time() + seconds(o.timeout_s)) {
    domain_ =
        check(dds_create_domain(static_cast<dds_domainid_t>(o.domain), loopback_config().c_str()),
              "cannot create domain " + std::to_string(o.domain));
    try {
      create_entities();
    } catch (...) {
      dds_delete(domain_);
      throw;
    }
  }
  ~Publisher() { dds_delete(domain_); }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Step 2: the observer's Announce, checked field by field.
  void wait_for_observer() {
    const dds_entity_t ws = check(dds_create_waitset(participant_), "cannot create a waitset");
    const dds_entity_t rc = check(dds_create_readcondition(announce_reader_, DDS_ANY_STATE),
                                  "cannot create a read condition");
    check(dds_waitset_attach(ws, rc, 0), "cannot attach the read condition");
    for (;;) {
      farm_Announce a{};
      void* ptrs[1] = {&a};
      dds_sample_info_t info[1];
      dds_return_t n;
      while ((n = dds_take(announce_reader_, ptrs, info, 1, 1)) > 0) {
        if (!info[0].valid_data) continue;
        std::fprintf(stderr,
                     "%s: Announce role %u turbine %u step %lld state %u protocol %u vendor '%s' "
                     "pid %u run_id '%s' scenario_hash %llu\n",
                     kProgram, a.role, a.turbine_id, static_cast<long long>(a.step), a.state,
                     a.protocol_version, a.vendor, a.pid, a.run_id,
                     static_cast<unsigned long long>(a.scenario_hash));
        if (a.role != farm_ROLE_OBSERVER) continue;
        check_announce(a);
        dds_delete(ws);
        return;
      }
      if (n < 0) throw dds_error("take on farm/Announce", n);
      const dds_return_t woke = dds_waitset_wait_until(ws, nullptr, 0, deadline_);
      if (woke < 0) throw dds_error("waiting for the Announce", woke);
      if (woke == 0) throw std::runtime_error("timeout: no observer Announce");
    }
  }

  // Step 3: every TurbineStatus, Start and Stop writer has matched a reader.
  void wait_for_readers() {
    std::vector<dds_entity_t> writers = status_writers_;
    writers.push_back(start_writer_);
    writers.push_back(stop_writer_);
    const dds_entity_t ws = check(dds_create_waitset(participant_), "cannot create a waitset");
    for (const dds_entity_t w : writers) {
      check(dds_set_status_mask(w, DDS_PUBLICATION_MATCHED_STATUS), "cannot set a status mask");
      check(dds_waitset_attach(ws, w, w), "cannot attach a writer");
    }
    for (;;) {
      bool all = true;
      for (const dds_entity_t w : writers) {
        dds_publication_matched_status_t st{};
        check(dds_get_publication_matched_status(w, &st), "publication matched status");
        all = all && st.current_count >= 1;
      }
      if (all) break;
      const dds_return_t woke = dds_waitset_wait_until(ws, nullptr, 0, deadline_);
      if (woke < 0) throw dds_error("waiting for readers", woke);
      if (woke == 0) throw std::runtime_error("timeout: the writers did not match the readers");
    }
    dds_delete(ws);
  }

  // Step 4.
  void publish() {
    farm_Start start{};
    copy_string(o_.run_id, start.run_id);
    start.step = o_.start_step;
    start.n_steps = o_.steps;
    start.n_turbines = static_cast<std::uint16_t>(o_.turbines);
    start.dt_ns = std::llround(o_.dt_s * 1e9);
    start.reference_period_steps = 1;
    write(start_writer_, &start, "farm/Start");

    const std::int64_t last = o_.start_step + o_.steps;
    for (std::int64_t step = o_.start_step; step <= last; ++step) {
      for (int t = 1; t <= o_.turbines; ++t) {
        const StepKey key{t, step};
        const StepKey previous{t, step - 1};
        if (o_.swap.count(key) != 0 && step < last) continue;  // sent after step + 1
        send_status(t, step);
        if (o_.swap.count(previous) != 0) send_status(t, step - 1);
      }
      if (step == o_.start_step && o_.foreign_turbine >= 0) {
        farm_TurbineStatus s = status_of(1, step);
        s.turbine_id = static_cast<std::uint16_t>(o_.foreign_turbine);
        write(status_writers_.front(), &s, "farm/TurbineStatus");
      }
    }

    farm_Stop stop{};
    copy_string(o_.run_id, stop.run_id);
    stop.step = last;
    stop.reason_code = static_cast<std::uint8_t>(o_.stop_reason);
    copy_string(o_.stop_reason == farm_STOP_COMPLETED ? "completed" : "interop test failure",
                stop.reason);
    write(stop_writer_, &stop, "farm/Stop");
  }

  // Step 5.
  void wait_for_acks() {
    std::vector<dds_entity_t> writers = status_writers_;
    writers.push_back(start_writer_);
    writers.push_back(stop_writer_);
    for (const dds_entity_t w : writers) {
      const dds_duration_t left = deadline_ - dds_time();
      const dds_return_t rc = dds_wait_for_acks(w, left > 0 ? left : 0);
      if (rc != DDS_RETCODE_OK) throw dds_error("waiting for acknowledgements", rc);
    }
  }

 private:
  void create_entities() {
    const Options& o = o_;
    participant_ =
        check(dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr),
              "cannot create a participant");
    const dds_entity_t t_status = topic(&farm_TurbineStatus_desc, "farm/TurbineStatus");
    const dds_entity_t t_start = topic(&farm_Start_desc, "farm/Start");
    const dds_entity_t t_stop = topic(&farm_Stop_desc, "farm/Stop");
    const dds_entity_t t_announce = topic(&farm_Announce_desc, "farm/Announce");
    Qos data, control_w, control_r;
    set_qos(data, false, true);
    set_qos(control_w, true, true);
    set_qos(control_r, true, false);
    for (int i = 0; i < o.turbines; ++i) {
      status_writers_.push_back(check(dds_create_writer(participant_, t_status, data.q, nullptr),
                                      "cannot create a farm/TurbineStatus writer"));
    }
    start_writer_ = check(dds_create_writer(participant_, t_start, control_w.q, nullptr),
                          "cannot create the farm/Start writer");
    stop_writer_ = check(dds_create_writer(participant_, t_stop, control_w.q, nullptr),
                         "cannot create the farm/Stop writer");
    announce_reader_ = check(dds_create_reader(participant_, t_announce, control_r.q, nullptr),
                             "cannot create the farm/Announce reader");
  }

  static dds_duration_t seconds(double s) { return static_cast<dds_duration_t>(s * 1e9); }

  dds_entity_t topic(const dds_topic_descriptor_t* desc, const char* name) {
    return check(dds_create_topic(participant_, desc, name, nullptr, nullptr),
                 std::string("cannot create topic ") + name);
  }

  void write(dds_entity_t writer, const void* sample, const char* topic) {
    const dds_return_t rc = dds_write(writer, sample);
    if (rc != DDS_RETCODE_OK) throw dds_error(std::string("write on ") + topic, rc);
  }

  void send_status(int turbine, std::int64_t step) {
    const StepKey key{turbine, step};
    if (o_.skip.count(key) != 0) return;
    farm_TurbineStatus s = status_of(turbine, step);
    if (o_.nan.count(key) != 0) s.wind_estimate_m_s = std::numeric_limits<double>::quiet_NaN();
    const dds_entity_t w = status_writers_[static_cast<std::size_t>(turbine - 1)];
    write(w, &s, "farm/TurbineStatus");
    if (o_.duplicate.count(key) != 0) write(w, &s, "farm/TurbineStatus");
  }

  void check_announce(const farm_Announce& a) const {
    std::string bad;
    auto expect = [&](bool ok, const std::string& what) {
      if (!ok) bad += (bad.empty() ? "" : ", ") + what;
    };
    expect(a.turbine_id == 0, "turbine_id != 0");
    expect(a.step == 0, "step != 0");
    expect(a.state == farm_STATE_READY, "state != STATE_READY");
    expect(a.protocol_version == 2, "protocol_version != 2");
    expect(std::strcmp(a.vendor, "fast") == 0, "vendor != 'fast'");
    expect(a.pid != 0, "pid == 0");
    expect(a.run_id[0] == '\0', "run_id not empty");
    expect(a.scenario_hash == 0, "scenario_hash != 0");
    if (!bad.empty()) throw std::runtime_error("the observer's Announce is wrong: " + bad);
  }

  const Options& o_;
  dds_time_t deadline_;
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  std::vector<dds_entity_t> status_writers_;
  dds_entity_t start_writer_ = 0;
  dds_entity_t stop_writer_ = 0;
  dds_entity_t announce_reader_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  try {
    if (!o.results.empty()) write_results(o);
    Publisher p(o);
    std::fprintf(stderr, "%s: domain %d, %d turbines, waiting for the observer\n", kProgram,
                 o.domain, o.turbines);
    p.wait_for_observer();
    p.wait_for_readers();
    p.publish();
    p.wait_for_acks();
    std::fprintf(stderr, "%s: published steps %lld..%lld for %d turbines, all acknowledged\n",
                 kProgram, static_cast<long long>(o.start_step),
                 static_cast<long long>(o.start_step + o.steps), o.turbines);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  }
}
