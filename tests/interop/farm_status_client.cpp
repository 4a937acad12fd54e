// farm_status_client: an independent observer of a wind-farm co-simulation run.
//
//   farm_status_client --domain D --turbines N --out FILE.csv [--timeout-s 300] [--drain-s 10]
//                      [--participants-per-host 32] [--security DIR --participant NAME]
//
// It proves that idl/farm.idl is the whole wire contract: it is built from that file alone (its
// own fastddsgen run, see CMakeLists.txt) with the Fast DDS 2.9 C++ API, and uses no header and no
// library of the project. Everything it relies on is written in farm.idl: the topic and type
// names, the QoS in its header comment, the constants (ROLE_OBSERVER, STATE_READY,
// STOP_COMPLETED) and the run-control handshake.
//
// What it does:
//  1. Joins domain D with the project's "loopback" network: UDPv4 only (no shared memory),
//     interface whitelist 127.0.0.1, metatraffic unicast on 127.0.0.1 (so no multicast
//     locator), unicast discovery to the initial peer 127.0.0.1 probing participant indices
//     0..31 (maxInitialPeersRange 32; --participants-per-host changes it, as the project's
//     BusOptions::participants_per_host does).
//     With --security DIR --participant NAME (a secured run, farm.idl "Secured runs"): DDS
//     Security's builtin plugins with the files of `farmsim security init DIR ...
//     --observers K`: DIR/ca/identity_ca.pem, DIR/ca/permissions_ca.pem, DIR/governance.p7s,
//     DIR/NAME/cert_fast.pem (the identity for Fast DDS), key.pem, permissions.p7s (NAME:
//     observer_<k>).
//  2. Reads farm/TurbineStatus (RELIABLE, VOLATILE, KEEP_ALL, XCDR1; secured: in the partition
//     farm.turbine.*, where a secured run's agents write it), farm/Start and farm/Stop
//     (RELIABLE, TRANSIENT_LOCAL, KEEP_ALL).
//  3. Once its TurbineStatus reader has matched N writers (the N turbine agents), publishes one
//     Announce on farm/Announce (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1): role ROLE_OBSERVER,
//     turbine_id 0, step 0, state STATE_READY, protocol_version 2, vendor "fast", pid, run_id "",
//     scenario_hash 0. A conductor started with `--observers 1` waits for it before Start.
//  4. Collects every TurbineStatus until a Stop arrives, then keeps collecting until the Start
//     is there and every turbine has reached the Stop's step, or --drain-s seconds pass (the
//     Stop may overtake the last statuses, which come from other writers, and even the Start,
//     whose writer may match later than the Stop's). Fails after --timeout-s seconds in all.
//  5. Checks, for every turbine 1..N: the steps arrive once each, in order, consecutive from
//     Start.step to Stop.step (inclusive); every double is finite (thrust_limit_n may be +inf);
//     no sample for another turbine id; Start.n_turbines == N; the Stop is STOP_COMPLETED at
//     Start.step + Start.n_steps with the Start's run_id.
//  6. Writes FILE.csv: a header and one row per received sample, grouped by turbine (ascending),
//     in arrival order within a turbine, doubles printed with %.17g (round-trip exact):
//       turbine_id,step,power_reference_w,demanded_power_w,u_w,power_w,thrust_estimate_n,
//       wind_estimate_m_s,thrust_limit_n,mode,greedy,available_power_w,region
//     The file is written whatever the outcome (timeout, failed check, signal).
//
// Exit status: 0 every check passed; 1 a check failed, the timeout passed or SIGINT/SIGTERM
// arrived (the reason is on stderr); 2 bad command line. Every DDS entity is deleted before it
// exits, on signals too. No polling: listeners queue what they take and wake the main thread
// through a condition variable; signals are taken by a sigwait() thread.
//
// Requirement on the run, not checkable here: a volatile sample reaches this client only if the
// agent's writer had matched its reader when it wrote. Matching is asynchronous, so the agents
// should wait for their TurbineStatus writers to match every expected reader (observers
// included) before they announce STATE_READY.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "farmPubSubTypes.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr const char* kProgram = "farm_status_client";
constexpr std::uint16_t kProtocolVersion = 2;
// Resource limits of farm.idl: 256 samples per instance, every uint16 key.
constexpr std::int32_t kMaxInstances = 65536;
constexpr std::int32_t kMaxSamplesPerInstance = 256;
constexpr std::int32_t kMaxSamples = kMaxInstances * kMaxSamplesPerInstance;
constexpr std::int32_t kMaxBlockingS = 10;
constexpr std::size_t kMaxReportedErrors = 40;

// ---- command line -----------------------------------------------------------------------------

struct Options {
  int domain = -1;
  int turbines = 0;
  std::string out;
  double timeout_s = 300;
  double drain_s = 10;
  int participants_per_host = 32;
  std::string security_dir;  // secured: the folder of `farmsim security init`
  std::string participant;   // secured: its participant (observer_<k>)
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "%s: %s\nusage: %s --domain D --turbines N --out FILE.csv [--timeout-s S] "
               "[--drain-s S] [--participants-per-host P] [--security DIR --participant "
               "NAME]\n",
               kProgram, problem.c_str(), kProgram);
  std::exit(2);
}

long parse_long(const std::string& flag, const char* text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) {
    usage(flag + " expects an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
          ", got '" + text + "'");
  }
  return v;
}

double parse_seconds(const std::string& flag, const char* text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !std::isfinite(v) || !(v > 0) || v > 1e6) {
    usage(flag + " expects a number of seconds in (0, 1e6], got '" + text + "'");
  }
  return v;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") usage("help");
    if (i + 1 >= argc) usage("option '" + flag + "' needs a value (or is unknown)");
    const char* value = argv[++i];
    if (flag == "--domain") {
      o.domain = static_cast<int>(parse_long(flag, value, 0, 232));
    } else if (flag == "--turbines") {
      o.turbines = static_cast<int>(parse_long(flag, value, 1, 65535));
    } else if (flag == "--out") {
      o.out = value;
    } else if (flag == "--timeout-s") {
      o.timeout_s = parse_seconds(flag, value);
    } else if (flag == "--drain-s") {
      o.drain_s = parse_seconds(flag, value);
    } else if (flag == "--participants-per-host") {
      o.participants_per_host = static_cast<int>(parse_long(flag, value, 1, 120));
    } else if (flag == "--security") {
      o.security_dir = value;
    } else if (flag == "--participant") {
      o.participant = value;
    } else {
      usage("unknown option '" + flag + "'");
    }
  }
  if (o.domain < 0) usage("--domain is required");
  if (o.turbines < 1) usage("--turbines is required");
  if (o.out.empty()) usage("--out is required");
  if (o.security_dir.empty() != o.participant.empty())
    usage("--security DIR and --participant NAME go together");
  // RTPS ports (7400 + 250 d + 11 + 2 i) must fit for every participant index i probed.
  if (7400L + 250L * o.domain + 11 + 2L * (o.participants_per_host - 1) > 65535) {
    usage("domain " + std::to_string(o.domain) + " cannot hold " +
          std::to_string(o.participants_per_host) + " participants per host");
  }
  return o;
}

// ---- what the listeners hand to the main thread -----------------------------------------------

struct Inbox {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<farm::TurbineStatus> statuses;  // arrival order
  std::vector<farm::Start> starts;
  std::vector<farm::Stop> stops;
  int status_writers = 0;  // TurbineStatus writers currently matched
  int signal = 0;          // SIGINT/SIGTERM received
};

// Takes every valid sample of a reader into `queue` (Fast's receive thread), then wakes main.
template <class T>
class TakingListener final : public dds::DataReaderListener {
 public:
  TakingListener(Inbox& inbox, std::vector<T> Inbox::*queue) : inbox_(inbox), queue_(queue) {}

  void on_data_available(dds::DataReader* reader) override {
    std::vector<T> batch;
    T sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) batch.push_back(sample);  // instance-state changes are no signal
    }
    if (batch.empty()) return;
    {
      std::lock_guard lock(inbox_.mutex);
      auto& q = inbox_.*queue_;
      q.insert(q.end(), batch.begin(), batch.end());
    }
    inbox_.changed.notify_all();
  }

  void on_subscription_matched(dds::DataReader*,
                               const dds::SubscriptionMatchedStatus& status) override {
    if constexpr (!std::is_same_v<T, farm::TurbineStatus>) return;
    {
      std::lock_guard lock(inbox_.mutex);
      inbox_.status_writers = status.current_count;
    }
    inbox_.changed.notify_all();
  }

 private:
  Inbox& inbox_;
  std::vector<T> Inbox::*queue_;
};

// ---- the DDS entities -------------------------------------------------------------------------

void set_limits(dds::ResourceLimitsQosPolicy& r) {
  r.max_samples = kMaxSamples;
  r.max_instances = kMaxInstances;
  r.max_samples_per_instance = kMaxSamplesPerInstance;
}

dds::DataReaderQos reader_qos(bool transient_local) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind =
      transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  set_limits(q.resource_limits());
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
  return q;
}

dds::DataWriterQos announce_writer_qos() {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(kMaxBlockingS, 0);
  q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  set_limits(q.resource_limits());
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.writer_data_lifecycle().autodispose_unregistered_instances = false;
  q.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};
  return q;
}

std::string cwd() {
  char buf[4096];
  return ::getcwd(buf, sizeof buf) != nullptr ? std::string(buf) : std::string(".");
}

// The project's "loopback" network, built in code (a copy of the constant, not the default QoS,
// so no XML profile found in the environment changes it).
dds::DomainParticipantQos participant_qos(const Options& o) {
  const int participants_per_host = o.participants_per_host;
  dds::DomainParticipantQos q = dds::PARTICIPANT_QOS_DEFAULT;
  q.name(kProgram);
  q.transport().use_builtin_transports = false;  // no shared memory
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(participants_per_host);
  q.transport().user_transports.push_back(udp);
  Locator_t loopback;  // port 0: the well-known port of this participant's index
  IPLocator::setIPv4(loopback, "127.0.0.1");
  q.wire_protocol().builtin.initialPeersList.push_back(loopback);
  q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loopback);
  if (!o.security_dir.empty()) {
    // The OMG builtin plugins, every file as a file:// URI (Fast DDS 2.9 takes no other form).
    const std::string dir =
        o.security_dir[0] == '/' ? o.security_dir : cwd() + "/" + o.security_dir;
    const std::string own = dir + "/" + o.participant;
    const std::pair<const char*, std::string> properties[] = {
        {"dds.sec.auth.plugin", "builtin.PKI-DH"},
        {"dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + dir + "/ca/identity_ca.pem"},
        {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + own + "/cert_fast.pem"},
        {"dds.sec.auth.builtin.PKI-DH.private_key", "file://" + own + "/key.pem"},
        {"dds.sec.access.plugin", "builtin.Access-Permissions"},
        {"dds.sec.access.builtin.Access-Permissions.permissions_ca",
         "file://" + dir + "/ca/permissions_ca.pem"},
        {"dds.sec.access.builtin.Access-Permissions.governance",
         "file://" + dir + "/governance.p7s"},
        {"dds.sec.access.builtin.Access-Permissions.permissions",
         "file://" + own + "/permissions.p7s"},
        {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
    for (const auto& [name, value] : properties)
      q.properties().properties().emplace_back(name, value);
  }
  return q;
}

std::runtime_error dds_error(const std::string& what) {
  return std::runtime_error("Fast DDS: " + what);
}

class Client {
 public:
  Client(const Options& o, Inbox& inbox)
      : status_listener_(inbox, &Inbox::statuses),
        start_listener_(inbox, &Inbox::starts),
        stop_listener_(inbox, &Inbox::stops) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(o.domain, participant_qos(o));
    if (participant_ == nullptr) {
      throw dds_error("cannot create a participant in domain " + std::to_string(o.domain));
    }
    try {
      auto* subscriber = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      auto* publisher = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      if (subscriber == nullptr || publisher == nullptr) {
        throw dds_error("cannot create the subscriber or the publisher");
      }
      const dds::StatusMask data = dds::StatusMask::data_available();
      make_reader<farm::StartPubSubType>(subscriber, "farm/Start", true, start_listener_, data);
      make_reader<farm::StopPubSubType>(subscriber, "farm/Stop", true, stop_listener_, data);
      // Secured, the agents write TurbineStatus in their turbine's partition only.
      dds::Subscriber* status_subscriber = subscriber;
      if (!o.security_dir.empty()) {
        dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
        sq.partition().push_back("farm.turbine.*");
        status_subscriber = participant_->create_subscriber(sq);
        if (status_subscriber == nullptr) throw dds_error("cannot create the subscriber");
      }
      make_reader<farm::TurbineStatusPubSubType>(
          status_subscriber, "farm/TurbineStatus", false, status_listener_,
          dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
      dds::Topic* topic = make_topic<farm::AnnouncePubSubType>("farm/Announce");
      announce_writer_ = publisher->create_datawriter(topic, announce_writer_qos());
      if (announce_writer_ == nullptr) throw dds_error("cannot create the farm/Announce writer");
    } catch (...) {
      destroy();
      throw;
    }
  }
  ~Client() { destroy(); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  void announce_ready() {
    farm::Announce a;
    a.role(farm::ROLE_OBSERVER);
    a.turbine_id(0);
    a.step(0);
    a.state(farm::STATE_READY);
    a.protocol_version(kProtocolVersion);
    a.vendor("fast");
    a.pid(static_cast<std::uint32_t>(::getpid()));
    a.run_id("");
    a.scenario_hash(0);
    const ReturnCode_t rc = announce_writer_->write(&a, dds::HANDLE_NIL);
    if (rc != ReturnCode_t::RETCODE_OK) {
      throw dds_error("publishing the Announce failed (return code " + std::to_string(rc()) + ")");
    }
  }

  // Deletes every entity; afterwards no listener runs any more.
  void destroy() noexcept {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
    announce_writer_ = nullptr;
  }

 private:
  template <class Support>
  dds::Topic* make_topic(const std::string& name) {
    dds::TypeSupport type(new Support());
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw dds_error("cannot register type " + type.get_type_name());
    }
    // The generated type name is farm.idl's scoped name, "farm::<Struct>", as Cyclone's.
    dds::Topic* topic =
        participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw dds_error("cannot create topic " + name);
    return topic;
  }

  template <class Support, class Listener>
  void make_reader(dds::Subscriber* subscriber, const std::string& name, bool transient_local,
                   Listener& listener, const dds::StatusMask& mask) {
    dds::Topic* topic = make_topic<Support>(name);
    if (subscriber->create_datareader(topic, reader_qos(transient_local), &listener, mask) ==
        nullptr) {
      throw dds_error("cannot create the " + name + " reader");
    }
  }

  // Declared before participant_: the listeners outlive the readers that call them.
  TakingListener<farm::TurbineStatus> status_listener_;
  TakingListener<farm::Start> start_listener_;
  TakingListener<farm::Stop> stop_listener_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::DataWriter* announce_writer_ = nullptr;
};

// ---- signals: a sigwait() thread turns SIGINT/SIGTERM into an Inbox event ----------------------

class SignalWatcher {
 public:
  // Blocks the signals in the calling thread; call before any other thread (DDS's) starts, so
  // they inherit the mask and the signals reach only the watcher.
  explicit SignalWatcher(Inbox& inbox) : inbox_(inbox) {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGUSR1);  // the destructor's wake-up
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set_, &sig) != 0) return;
        if (sig == SIGUSR1) {
          if (stopping_) return;
          continue;  // not ours
        }
        {
          std::lock_guard lock(inbox_.mutex);
          if (inbox_.signal == 0) inbox_.signal = sig;
        }
        inbox_.changed.notify_all();
      }
    });
  }
  ~SignalWatcher() {
    stopping_ = true;
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
  }
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  Inbox& inbox_;
  sigset_t set_{};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

// ---- checks and output ------------------------------------------------------------------------

class Report {
 public:
  void error(const std::string& message) {
    if (errors_ < kMaxReportedErrors) std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str());
    ++errors_;
  }
  std::size_t errors() const { return errors_; }
  void summary() const {
    if (errors_ > kMaxReportedErrors) {
      std::fprintf(stderr, "%s: ... %zu more errors not shown\n", kProgram,
                   errors_ - kMaxReportedErrors);
    }
  }

 private:
  std::size_t errors_ = 0;
};

std::string step_text(std::int64_t step) {
  return std::to_string(step);
}

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

void check_values(const farm::TurbineStatus& s, Report& report) {
  const std::pair<const char*, double> finite[] = {{"power_reference_w", s.power_reference_w()},
                                                   {"demanded_power_w", s.demanded_power_w()},
                                                   {"u_w", s.u_w()},
                                                   {"power_w", s.power_w()},
                                                   {"thrust_estimate_n", s.thrust_estimate_n()},
                                                   {"wind_estimate_m_s", s.wind_estimate_m_s()},
                                                   {"available_power_w", s.available_power_w()},
                                                   {"region", s.region()}};
  const std::string where =
      "turbine " + std::to_string(s.turbine_id()) + ", step " + step_text(s.step()) + ": ";
  for (const auto& [name, v] : finite) {
    if (!std::isfinite(v)) {
      report.error(where + name + " = " + number_text(v) + " (must be finite)");
    }
  }
  const double limit = s.thrust_limit_n();
  if (std::isnan(limit) || limit == -HUGE_VAL) {
    report.error(where + "thrust_limit_n = " + number_text(limit) + " (must be finite or +inf)");
  }
}

// Steps of one turbine, in arrival order, against first..last.
void check_sequence(int turbine, const std::vector<const farm::TurbineStatus*>& samples,
                    std::int64_t first, std::int64_t last, Report& report) {
  const std::string who = "turbine " + std::to_string(turbine) + ": ";
  std::int64_t expect = first;  // the next step due
  for (const auto* s : samples) {
    const std::int64_t step = s->step();
    if (step == expect) {
      ++expect;
      continue;
    }
    if (step < first || step > last) {
      report.error(who + "step " + step_text(step) + " is outside the run's steps " +
                   step_text(first) + ".." + step_text(last));
    } else if (step == expect - 1) {
      report.error(who + "step " + step_text(step) + " received twice (duplicate)");
    } else if (step < expect) {
      report.error(who + "step " + step_text(step) + " arrived after step " +
                   step_text(expect - 1) + " (out of order or duplicate)");
    } else {
      report.error(who + "step" + (step - expect > 1 ? "s " : " ") + step_text(expect) +
                   (step - expect > 1 ? ".." + step_text(step - 1) : "") + " missing (step " +
                   step_text(step) + " followed step " + step_text(expect - 1) + ")");
      expect = step + 1;
    }
  }
  if (samples.empty()) {
    report.error(who + "no TurbineStatus received (expected steps " + step_text(first) + ".." +
                 step_text(last) + ")");
  } else if (expect <= last) {
    report.error(who + "steps " + step_text(expect) + ".." + step_text(last) +
                 " missing at the end (last step received in order: " + step_text(expect - 1) +
                 ")");
  }
}

void check_run(const Options& o, const Inbox& in, Report& report) {
  if (in.starts.empty()) {
    report.error("no Start sample received");
    return;
  }
  const farm::Start& start = in.starts.front();
  for (const auto& s : in.starts) {
    if (!(s == start)) report.error("received two different Start samples");
  }
  if (start.n_turbines() != o.turbines) {
    report.error("Start.n_turbines = " + std::to_string(start.n_turbines()) + " but --turbines " +
                 std::to_string(o.turbines));
  }
  if (in.stops.empty()) return;  // the caller reported the timeout or the signal
  const farm::Stop& stop = in.stops.front();
  if (stop.reason_code() != farm::STOP_COMPLETED) {
    report.error("the run stopped with reason_code " + std::to_string(stop.reason_code()) + " (\"" +
                 stop.reason().to_string() + "\") at step " + step_text(stop.step()));
  } else if (stop.step() != start.step() + start.n_steps()) {
    report.error("Stop.step = " + step_text(stop.step()) +
                 " but Start.step + Start.n_steps = " + step_text(start.step() + start.n_steps()));
  }
  if (stop.run_id() != start.run_id()) {
    report.error("Stop.run_id '" + stop.run_id().to_string() + "' differs from Start.run_id '" +
                 start.run_id().to_string() + "'");
  }
  if (stop.step() < start.step()) {
    report.error("Stop.step " + step_text(stop.step()) + " is before Start.step " +
                 step_text(start.step()));
    return;
  }
  std::vector<std::vector<const farm::TurbineStatus*>> per(static_cast<std::size_t>(o.turbines) +
                                                           1);
  for (const auto& s : in.statuses) {
    check_values(s, report);
    if (s.turbine_id() < 1 || s.turbine_id() > o.turbines) {
      report.error("TurbineStatus for turbine id " + std::to_string(s.turbine_id()) +
                   " (outside 1.." + std::to_string(o.turbines) + ") at step " +
                   step_text(s.step()));
      continue;
    }
    per[s.turbine_id()].push_back(&s);
  }
  for (int t = 1; t <= o.turbines; ++t) {
    check_sequence(t, per[static_cast<std::size_t>(t)], start.step(), stop.step(), report);
  }
}

// True once every turbine 1..N has a sample at or after `last`.
bool all_reached(const std::vector<farm::TurbineStatus>& statuses, int turbines,
                 std::int64_t last) {
  std::vector<bool> done(static_cast<std::size_t>(turbines) + 1, false);
  int count = 0;
  for (const auto& s : statuses) {
    const auto id = s.turbine_id();
    if (id >= 1 && id <= turbines && s.step() >= last && !done[id]) {
      done[id] = true;
      ++count;
    }
  }
  return count == turbines;
}

bool write_csv(std::FILE* f, const std::vector<farm::TurbineStatus>& statuses) {
  std::vector<const farm::TurbineStatus*> rows;
  rows.reserve(statuses.size());
  for (const auto& s : statuses) rows.push_back(&s);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto* a, const auto* b) { return a->turbine_id() < b->turbine_id(); });
  std::fputs(
      "turbine_id,step,power_reference_w,demanded_power_w,u_w,power_w,thrust_estimate_n,"
      "wind_estimate_m_s,thrust_limit_n,mode,greedy,available_power_w,region\n",
      f);
  for (const auto* s : rows) {
    std::fprintf(f, "%u,%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%d,%.17g,%.17g\n",
                 static_cast<unsigned>(s->turbine_id()), static_cast<long long>(s->step()),
                 s->power_reference_w(), s->demanded_power_w(), s->u_w(), s->power_w(),
                 s->thrust_estimate_n(), s->wind_estimate_m_s(), s->thrust_limit_n(),
                 static_cast<unsigned>(s->mode()), s->greedy() ? 1 : 0, s->available_power_w(),
                 s->region());
  }
  return std::fflush(f) == 0 && std::ferror(f) == 0;
}

int run(const Options& o) {
  std::FILE* out = std::fopen(o.out.c_str(), "w");  // fail now, not after the run
  if (out == nullptr) {
    std::fprintf(stderr, "%s: cannot write %s: %s\n", kProgram, o.out.c_str(),
                 std::strerror(errno));
    return 1;
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out_guard(out, &std::fclose);

  Inbox inbox;
  SignalWatcher signals(inbox);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.timeout_s));
  Report report;
  std::string failure;  // why collection ended early, if it did
  {
    Client client(o, inbox);
    std::unique_lock lock(inbox.mutex);
    // 1. the N agents' writers
    std::fprintf(stderr, "%s: domain %d, waiting for %d TurbineStatus writers\n", kProgram,
                 o.domain, o.turbines);
    const bool matched = inbox.changed.wait_until(
        lock, deadline, [&] { return inbox.signal != 0 || inbox.status_writers >= o.turbines; });
    if (inbox.signal == 0 && matched) {
      lock.unlock();
      client.announce_ready();
      std::fprintf(stderr, "%s: matched %d TurbineStatus writers, announced READY\n", kProgram,
                   o.turbines);
      lock.lock();
      // 2. until the Stop
      inbox.changed.wait_until(lock, deadline,
                               [&] { return inbox.signal != 0 || !inbox.stops.empty(); });
      if (inbox.signal == 0 && !inbox.stops.empty()) {
        // 3. what the Stop may have overtaken: statuses (other writers) and even the Start
        // (its writer may match this reader after the Stop's writer did; it is transient-local)
        const std::int64_t last = inbox.stops.front().step();
        const auto drain_end =
            std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(o.drain_s)));
        inbox.changed.wait_until(lock, drain_end, [&] {
          return inbox.signal != 0 ||
                 (!inbox.starts.empty() && all_reached(inbox.statuses, o.turbines, last));
        });
      } else if (inbox.signal == 0) {
        failure = "timeout: no Stop within " + number_text(o.timeout_s) + " s (received " +
                  std::to_string(inbox.statuses.size()) + " TurbineStatus samples, " +
                  (inbox.starts.empty() ? "no Start" : "Start received") + ")";
      }
    } else if (inbox.signal == 0) {
      failure = "timeout: matched only " + std::to_string(inbox.status_writers) + " of " +
                std::to_string(o.turbines) + " TurbineStatus writers within " +
                number_text(o.timeout_s) + " s";
    }
    if (inbox.signal != 0) {
      failure = std::string("interrupted by ") + (inbox.signal == SIGINT ? "SIGINT" : "SIGTERM");
    }
    lock.unlock();
    client.destroy();  // no listener runs after this: the inbox is ours alone
  }

  if (!failure.empty()) report.error(failure);
  if (failure.empty() || !inbox.starts.empty()) check_run(o, inbox, report);
  if (!write_csv(out, inbox.statuses)) report.error("error writing " + o.out);
  report.summary();
  if (report.errors() != 0) {
    std::fprintf(stderr, "%s: FAILED (%zu errors, %zu TurbineStatus samples in %s)\n", kProgram,
                 report.errors(), inbox.statuses.size(), o.out.c_str());
    return 1;
  }
  const auto& start = inbox.starts.front();
  std::printf("%s: OK: run '%s', %d turbines, steps %lld..%lld, %zu TurbineStatus samples -> %s\n",
              kProgram, start.run_id().c_str(), o.turbines, static_cast<long long>(start.step()),
              static_cast<long long>(inbox.stops.front().step()), inbox.statuses.size(),
              o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  }
}
