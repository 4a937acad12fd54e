// The Fast DDS 2.9 adapter (DCPS C++ API, types from fastddsgen: ::farm::<Struct>).
//
// One DomainParticipant per bus, configured in code from BusOptions (network.h): no XML profile
// and no environment variable changes what a run does (the QoS objects are built from the
// library's constants, which the XML default profile does not touch). Readers take inside
// on_data_available (the listener runs on Fast's receive threads; it only converts and queues),
// which also saves a thread hand-off per hop (shared/notes/latency.md).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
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
#include <array>
#include <atomic>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fast/farmPubSubTypes.h"
#include "transport/detail/adapters.h"
#include "transport/detail/network.h"
#include "transport/detail/qos.h"
#include "transport/detail/queued_bus.h"
#include "transport/detail/thread_id_cache.h"

namespace farm::transport::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// ---- plain <-> generated ----------------------------------------------------------------------

template <class T>
struct Wire;
template <>
struct Wire<TurbineMeasurement> {
  using Type = ::farm::TurbineMeasurement;
  using Support = ::farm::TurbineMeasurementPubSubType;
};
template <>
struct Wire<TurbineCommand> {
  using Type = ::farm::TurbineCommand;
  using Support = ::farm::TurbineCommandPubSubType;
};
template <>
struct Wire<TurbineStatus> {
  using Type = ::farm::TurbineStatus;
  using Support = ::farm::TurbineStatusPubSubType;
};
template <>
struct Wire<FarmReference> {
  using Type = ::farm::FarmReference;
  using Support = ::farm::FarmReferencePubSubType;
};
template <>
struct Wire<PlantTruth> {
  using Type = ::farm::PlantTruth;
  using Support = ::farm::PlantTruthPubSubType;
};
template <>
struct Wire<TurbineTrim> {
  using Type = ::farm::TurbineTrim;
  using Support = ::farm::TurbineTrimPubSubType;
};
template <>
struct Wire<FarmStatus> {
  using Type = ::farm::FarmStatus;
  using Support = ::farm::FarmStatusPubSubType;
};
template <>
struct Wire<PlantRecord> {
  using Type = ::farm::PlantRecord;
  using Support = ::farm::PlantRecordPubSubType;
};
template <>
struct Wire<StatusRecord> {
  using Type = ::farm::StatusRecord;
  using Support = ::farm::StatusRecordPubSubType;
};
template <>
struct Wire<Announce> {
  using Type = ::farm::Announce;
  using Support = ::farm::AnnouncePubSubType;
};
template <>
struct Wire<Start> {
  using Type = ::farm::Start;
  using Support = ::farm::StartPubSubType;
};
template <>
struct Wire<Stop> {
  using Type = ::farm::Stop;
  using Support = ::farm::StopPubSubType;
};
template <>
struct Wire<ParticipantReport> {
  using Type = ::farm::ParticipantReport;
  using Support = ::farm::ParticipantReportPubSubType;
};

// Strings were validated (<= 64 bytes, no NUL), so fixed_string<64> holds them whole.
void to_wire(const TurbineMeasurement& s, ::farm::TurbineMeasurement& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.rotor_speed_rad_s(s.rotor_speed_rad_s);
  w.generator_speed_rad_s(s.generator_speed_rad_s);
  w.generator_torque_n_m(s.generator_torque_n_m);
  w.pitch_rad(s.pitch_rad);
  w.electrical_power_w(s.electrical_power_w);
  w.local_control(s.local_control);
}
void from_wire(const ::farm::TurbineMeasurement& w, TurbineMeasurement& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.rotor_speed_rad_s = w.rotor_speed_rad_s();
  s.generator_speed_rad_s = w.generator_speed_rad_s();
  s.generator_torque_n_m = w.generator_torque_n_m();
  s.pitch_rad = w.pitch_rad();
  s.electrical_power_w = w.electrical_power_w();
  s.local_control = w.local_control();
}

void to_wire(const TurbineCommand& s, ::farm::TurbineCommand& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.pitch_command_rad(s.pitch_command_rad);
  w.torque_command_n_m(s.torque_command_n_m);
}
void from_wire(const ::farm::TurbineCommand& w, TurbineCommand& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.pitch_command_rad = w.pitch_command_rad();
  s.torque_command_n_m = w.torque_command_n_m();
}

void to_wire(const TurbineStatus& s, ::farm::TurbineStatus& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.power_reference_w(s.power_reference_w);
  w.demanded_power_w(s.demanded_power_w);
  w.u_w(s.u_w);
  w.power_w(s.power_w);
  w.thrust_estimate_n(s.thrust_estimate_n);
  w.wind_estimate_m_s(s.wind_estimate_m_s);
  w.thrust_limit_n(s.thrust_limit_n);
  w.mode(s.mode);
  w.greedy(s.greedy);
  w.available_power_w(s.available_power_w);
  w.region(s.region);
}
void from_wire(const ::farm::TurbineStatus& w, TurbineStatus& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.power_reference_w = w.power_reference_w();
  s.demanded_power_w = w.demanded_power_w();
  s.u_w = w.u_w();
  s.power_w = w.power_w();
  s.thrust_estimate_n = w.thrust_estimate_n();
  s.wind_estimate_m_s = w.wind_estimate_m_s();
  s.thrust_limit_n = w.thrust_limit_n();
  s.mode = w.mode();
  s.greedy = w.greedy();
  s.available_power_w = w.available_power_w();
  s.region = w.region();
}

void to_wire(const FarmReference& s, ::farm::FarmReference& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.effective_step(s.effective_step);
  w.power_reference_w(s.power_reference_w);
  w.thrust_limit_n(s.thrust_limit_n);
  w.hold_steps(s.hold_steps);
}
void from_wire(const ::farm::FarmReference& w, FarmReference& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.effective_step = w.effective_step();
  s.power_reference_w = w.power_reference_w();
  s.thrust_limit_n = w.thrust_limit_n();
  s.hold_steps = w.hold_steps();
}

void to_wire(const PlantTruth& s, ::farm::PlantTruth& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.wind_m_s(s.wind_m_s);
  w.thrust_n(s.thrust_n);
  w.tower_base_moment_n_m(s.tower_base_moment_n_m);
  w.aero_torque_n_m(s.aero_torque_n_m);
  w.tower_top_displacement_m(s.tower_top_displacement_m);
  w.tower_top_velocity_m_s(s.tower_top_velocity_m_s);
  w.tip_speed_ratio(s.tip_speed_ratio);
  w.power_coefficient(s.power_coefficient);
  w.thrust_coefficient(s.thrust_coefficient);
}
void from_wire(const ::farm::PlantTruth& w, PlantTruth& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.wind_m_s = w.wind_m_s();
  s.thrust_n = w.thrust_n();
  s.tower_base_moment_n_m = w.tower_base_moment_n_m();
  s.aero_torque_n_m = w.aero_torque_n_m();
  s.tower_top_displacement_m = w.tower_top_displacement_m();
  s.tower_top_velocity_m_s = w.tower_top_velocity_m_s();
  s.tip_speed_ratio = w.tip_speed_ratio();
  s.power_coefficient = w.power_coefficient();
  s.thrust_coefficient = w.thrust_coefficient();
}

void to_wire(const TurbineTrim& s, ::farm::TurbineTrim& w) {
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.wind_m_s(s.wind_m_s);
  w.u_w(s.u_w);
  w.demanded_power_w(s.demanded_power_w);
}
void from_wire(const ::farm::TurbineTrim& w, TurbineTrim& s) {
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.wind_m_s = w.wind_m_s();
  s.u_w = w.u_w();
  s.demanded_power_w = w.demanded_power_w();
}

void to_wire(const FarmStatus& s, ::farm::FarmStatus& w) {
  w.step(s.step);
  w.demand_w(s.demand_w);
  w.redistributed_w(s.redistributed_w);
  w.available_at_start_w(s.available_at_start_w);
}
void from_wire(const ::farm::FarmStatus& w, FarmStatus& s) {
  s.step = w.step();
  s.demand_w = w.demand_w();
  s.redistributed_w = w.redistributed_w();
  s.available_at_start_w = w.available_at_start_w();
}

// farm.idl's arrays have bus.h's length, so entry j is entry j on both sides.
template <class Array>
inline constexpr std::size_t kLength = std::tuple_size_v<std::remove_cvref_t<Array>>;
static_assert(kLength<decltype(::farm::PlantRecord{}.measurements())> == kPlantRecordTurbines);
static_assert(kLength<decltype(::farm::PlantRecord{}.commands())> == kPlantRecordTurbines);
static_assert(kLength<decltype(::farm::PlantRecord{}.truths())> == kPlantRecordTurbines);

// Every entry, those from `count` on too (zero by bus.h's contract): the record travels as it was
// published, like every other sample.
void to_wire(const PlantRecord& s, ::farm::PlantRecord& w) {
  w.block(s.block);
  w.step(s.step);
  w.count(s.count);
  for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
    to_wire(s.measurements[j], w.measurements()[j]);
    to_wire(s.commands[j], w.commands()[j]);
    to_wire(s.truths[j], w.truths()[j]);
  }
}
void from_wire(const ::farm::PlantRecord& w, PlantRecord& s) {
  s.block = w.block();
  s.step = w.step();
  s.count = w.count();
  for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
    from_wire(w.measurements()[j], s.measurements[j]);
    from_wire(w.commands()[j], s.commands[j]);
    from_wire(w.truths()[j], s.truths[j]);
  }
}

static_assert(kLength<decltype(::farm::StatusRecord{}.statuses())> == kStatusRecordTurbines);

void to_wire(const StatusRecord& s, ::farm::StatusRecord& w) {
  w.block(s.block);
  w.step(s.step);
  w.count(s.count);
  for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) to_wire(s.statuses[j], w.statuses()[j]);
}
void from_wire(const ::farm::StatusRecord& w, StatusRecord& s) {
  s.block = w.block();
  s.step = w.step();
  s.count = w.count();
  for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) from_wire(w.statuses()[j], s.statuses[j]);
}

void to_wire(const Announce& s, ::farm::Announce& w) {
  w.role(static_cast<std::uint8_t>(s.role));
  w.turbine_id(s.turbine_id);
  w.step(s.step);
  w.state(static_cast<std::uint8_t>(s.state));
  w.protocol_version(s.protocol_version);
  w.vendor(s.vendor);
  w.pid(s.pid);
  w.run_id(s.run_id);
  w.scenario_hash(s.scenario_hash);
}
void from_wire(const ::farm::Announce& w, Announce& s) {
  s.role = static_cast<Role>(w.role());
  s.turbine_id = w.turbine_id();
  s.step = w.step();
  s.state = static_cast<ParticipantState>(w.state());
  s.protocol_version = w.protocol_version();
  s.vendor = w.vendor().to_string();
  s.pid = w.pid();
  s.run_id = w.run_id().to_string();
  s.scenario_hash = w.scenario_hash();
}

void to_wire(const Start& s, ::farm::Start& w) {
  w.run_id(s.run_id);
  w.step(s.step);
  w.n_steps(s.n_steps);
  w.n_turbines(s.n_turbines);
  w.dt_ns(s.dt_ns);
  w.reference_period_steps(s.reference_period_steps);
  w.real_time(s.real_time);
  w.start_wall_ns(s.start_wall_ns);
}
void from_wire(const ::farm::Start& w, Start& s) {
  s.run_id = w.run_id().to_string();
  s.step = w.step();
  s.n_steps = w.n_steps();
  s.n_turbines = w.n_turbines();
  s.dt_ns = w.dt_ns();
  s.reference_period_steps = w.reference_period_steps();
  s.real_time = w.real_time();
  s.start_wall_ns = w.start_wall_ns();
}

void to_wire(const Stop& s, ::farm::Stop& w) {
  w.run_id(s.run_id);
  w.step(s.step);
  w.reason_code(static_cast<std::uint8_t>(s.reason_code));
  w.reason(s.reason);
}
void from_wire(const ::farm::Stop& w, Stop& s) {
  s.run_id = w.run_id().to_string();
  s.step = w.step();
  s.reason_code = static_cast<StopReason>(w.reason_code());
  s.reason = w.reason().to_string();
}

void to_wire(const ParticipantReport& s, ::farm::ParticipantReport& w) {
  w.role(static_cast<std::uint8_t>(s.role));
  w.turbine_id(s.turbine_id);
  w.run_id(s.run_id);
  w.step(s.step);
  w.rejected_non_finite(s.rejected_non_finite);
  w.rejected_out_of_range(s.rejected_out_of_range);
  w.rejected_unknown_turbine(s.rejected_unknown_turbine);
  w.rejected_past_step(s.rejected_past_step);
  w.rejected_duplicate(s.rejected_duplicate);
  w.mode_switches(s.mode_switches);
  w.controller_rejections(s.controller_rejections);
  w.solver_rhs_evaluations(s.solver_rhs_evaluations);
  w.solver_internal_steps(s.solver_internal_steps);
  w.late_inputs(s.late_inputs);
  w.safe_mode_entries(s.safe_mode_entries);
  w.retakes(s.retakes);
}
void from_wire(const ::farm::ParticipantReport& w, ParticipantReport& s) {
  s.role = static_cast<Role>(w.role());
  s.turbine_id = w.turbine_id();
  s.run_id = w.run_id().to_string();
  s.step = w.step();
  s.rejected_non_finite = w.rejected_non_finite();
  s.rejected_out_of_range = w.rejected_out_of_range();
  s.rejected_unknown_turbine = w.rejected_unknown_turbine();
  s.rejected_past_step = w.rejected_past_step();
  s.rejected_duplicate = w.rejected_duplicate();
  s.mode_switches = w.mode_switches();
  s.controller_rejections = w.controller_rejections();
  s.solver_rhs_evaluations = w.solver_rhs_evaluations();
  s.solver_internal_steps = w.solver_internal_steps();
  s.late_inputs = w.late_inputs();
  s.safe_mode_entries = w.safe_mode_entries();
  s.retakes = w.retakes();
}

// ---- QoS and participant ----------------------------------------------------------------------

void set_limits(dds::ResourceLimitsQosPolicy& r, const TopicQos& q) {
  r.max_samples = kMaxSamples;
  r.max_instances = kMaxInstances;
  r.max_samples_per_instance = q.max_samples_per_instance;
}

eprosima::fastrtps::Duration_t duration_of(std::chrono::milliseconds d) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                        static_cast<std::uint32_t>(ns % 1000000000));
}

// large_receive_buffers: the kernel grants kSocketReceiveBufferBytes (receive_buffer_granted).
dds::DataWriterQos writer_qos(Topic topic, bool real_time, bool large_receive_buffers) {
  const TopicQos q = topic_qos(topic, real_time);
  dds::DataWriterQos w = dds::DATAWRITER_QOS_DEFAULT;
  w.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  w.reliability().max_blocking_time = duration_of(kWriteBlocking);
  w.durability().kind =
      q.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  w.history().kind = q.writer_keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  w.history().depth = q.writer_depth;
  set_limits(w.resource_limits(), q);
  w.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  w.writer_data_lifecycle().autodispose_unregistered_instances = false;
  w.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};
  // Every sample over UDP, as between vendors (network.h): Fast DDS's default (AUTO) would share
  // the history of an unkeyed topic (Start, Stop, FarmStatus) through a file in /dev/shm, which a
  // killed process leaves behind.
  w.data_sharing().off();
  // A reliable writer frees its KEEP_ALL history only when its readers acknowledge, and they
  // acknowledge on a heartbeat: with the 3 s default a writer of 100+ samples a second filled its
  // 256-sample history and blocked until the next one (11 ms per lock-step step). qos.h has the
  // measured values of both timings.
  // Per-step data of a lock-step run needs them less often, where the socket buffers are large
  // enough for a datagram to be lost only rarely (kFastStepHeartbeatPeriod).
  const bool slow_repairs = !is_run_control(topic) && !real_time && large_receive_buffers;
  w.reliable_writer_qos().times.heartbeatPeriod =
      duration_of(slow_repairs ? kFastStepHeartbeatPeriod : kHeartbeatPeriod);
  // At most one event-thread wake-up per suppression period and reader instead of one per
  // sample sent (qos.h).
  w.reliable_writer_qos().times.nackSupressionDuration =
      duration_of(slow_repairs ? kFastStepNackSuppression : kFastNackSuppression);
  return w;
}

dds::DataReaderQos reader_qos(Topic topic, bool real_time) {
  const TopicQos q = topic_qos(topic, real_time);
  dds::DataReaderQos r = dds::DATAREADER_QOS_DEFAULT;
  r.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  r.durability().kind =
      q.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  r.history().kind = q.reader_keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  r.history().depth = 1;
  set_limits(r.resource_limits(), q);
  r.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  r.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
  r.data_sharing().off();  // see writer_qos
  return r;
}

dds::DomainParticipantQos participant_qos(const BusOptions& o) {
  // A copy of the constant, not get_default_participant_qos(): an XML profile found through
  // FASTRTPS_DEFAULT_PROFILES_FILE or the working directory must not change a run.
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name(o.participant_name);
  pq.transport().use_builtin_transports = false;  // no shared memory: UDPv4 only
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (o.network == Network::kLoopback) udp->interfaceWhiteList.emplace_back("127.0.0.1");
  if (o.participant_index != kAutoParticipantIndex)
    pq.wire_protocol().participant_id = o.participant_index;
  if (o.network != Network::kMulticast) {
    // A peer locator without a port is probed on maxInitialPeersRange indices; with one, on
    // that port only (BusOptions::announce_to).
    udp->maxInitialPeersRange = static_cast<std::uint32_t>(o.participants_per_host);
    for (const auto& peer : resolved_peers(o)) {
      Locator_t locator;
      IPLocator::setIPv4(locator, peer);
      if (o.announce_to.empty()) pq.wire_protocol().builtin.initialPeersList.push_back(locator);
      for (int i : o.announce_to) {
        locator.port = static_cast<std::uint32_t>(discovery_port(o.domain_id, i));
        pq.wire_protocol().builtin.initialPeersList.push_back(locator);
      }
    }
  }
  if (!o.real_time) {  // qos.h, kLockStepParticipantLease; the announcements stay every 3 s
    pq.wire_protocol().builtin.discovery_config.leaseDuration =
        duration_of(kLockStepParticipantLease);
  }
  // The heartbeat piggybacked on the data every kFastHeartbeatBytes (qos.h): Fast DDS counts
  // against the send-buffer size, and its largest datagram may not exceed it (16 KiB still
  // holds Cyclone's largest, 14720 bytes).
  udp->sendBufferSize = kFastHeartbeatBytes;
  udp->maxMessageSize = kFastHeartbeatBytes;
  udp->receiveBufferSize = kSocketReceiveBufferBytes;  // capped by net.core.rmem_max
  pq.transport().user_transports.push_back(udp);
  return pq;
}

std::string rc_text(const ReturnCode_t& rc) {
  return "return code " + std::to_string(rc());
}

// ---- the bus ----------------------------------------------------------------------------------

class FastBus final : public QueuedBus {
 public:
  explicit FastBus(const BusOptions& options) : QueuedBus(options) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(options.domain_id, participant_qos(options));
    if (participant_ == nullptr) {
      throw std::runtime_error("Fast DDS: cannot create a participant in domain " +
                               std::to_string(options.domain_id));
    }
    try {
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      if (publisher_ == nullptr || subscriber_ == nullptr) {
        throw std::runtime_error("Fast DDS: cannot create a publisher or subscriber");
      }
      make_topic<TurbineMeasurement>();
      make_topic<TurbineCommand>();
      make_topic<TurbineStatus>();
      make_topic<FarmReference>();
      make_topic<PlantTruth>();
      make_topic<TurbineTrim>();
      make_topic<FarmStatus>();
      make_topic<PlantRecord>();
      make_topic<StatusRecord>();
      make_topic<Announce>();
      make_topic<Start>();
      make_topic<Stop>();
      make_topic<ParticipantReport>();
      for (Topic t : kAllTopics) {
        if (endpoints_[topic_index(t)].topic == nullptr) {
          throw std::logic_error("Fast DDS: no topic made for " + std::string(topic_name(t)));
        }
      }
    } catch (...) {
      destroy();
      throw;
    }
  }
  ~FastBus() override { destroy(); }

  std::size_t matched_readers(Topic topic) const override {
    if (!has_writer(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      dds::PublicationMatchedStatus st;
      w->writer->get_publication_matched_status(st);
      fewest = std::min(fewest, static_cast<std::size_t>(st.current_count));
    }
    return fewest;
  }
  std::size_t matched_writers(Topic topic) const override {
    if (!has_reader(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const auto* r : endpoints_[topic_index(topic)].readers) {
      dds::SubscriptionMatchedStatus st;
      r->get_subscription_matched_status(st);
      fewest = std::min(fewest, static_cast<std::size_t>(st.current_count));
    }
    return fewest;
  }
  bool wait_acknowledged(Topic topic, std::chrono::nanoseconds timeout) override {
    if (!has_writer(topic)) return true;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (w->writer->wait_for_acknowledgments(duration_of(std::max(left, {}))) !=
          ReturnCode_t::RETCODE_OK)
        return false;
    }
    return true;
  }

 protected:
  void create_reader(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      dds::Subscriber* sub = per_turbine(topic) ? turbine_subscriber(slot) : subscriber_;
      auto* reader = sub->create_datareader(e.topic, reader_qos(topic, options().real_time),
                                            e.listener.get(), dds::StatusMask::data_available());
      if (reader == nullptr) {
        throw std::runtime_error("Fast DDS: cannot create the reader of " +
                                 std::string(topic_name(topic)));
      }
      e.readers.push_back(reader);
    }
  }
  void create_writer(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      dds::Publisher* pub = per_turbine(topic)      ? turbine_publisher(slot)
                            : is_per_turbine(topic) ? every_turbine_publisher()
                                                    : publisher_;
      auto w = std::make_unique<Writer>();
      w->writer = pub->create_datawriter(
          e.topic, writer_qos(topic, options().real_time, large_receive_buffers_));
      if (w->writer == nullptr) {
        throw std::runtime_error("Fast DDS: cannot create the writer of " +
                                 std::string(topic_name(topic)));
      }
      e.writers.push_back(std::move(w));
    }
  }
  // The listener runs on Fast DDS's receive threads.
  bool receives_on_own_thread() const override { return true; }

  // Fast DDS sends each sample as it is written: nothing to keep packed.
  bool write(SampleRef sample, std::size_t slot, bool /*send_now*/) override {
    return std::visit([this, slot](const auto* s) { return write_one(*s, slot); }, sample);
  }

 private:
  // Takes every sample as it arrives (Fast's receive or the writer's thread) into the queue.
  template <class T>
  class Listener final : public dds::DataReaderListener {
   public:
    explicit Listener(FastBus& bus) : bus_(bus) {}
    void on_data_available(dds::DataReader* reader) override {
      typename Wire<T>::Type wire;
      dds::SampleInfo info;
      std::vector<Stamped<T>> batch;
      while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;  // instance-state changes are never a signal
        Stamped<T> s;
        s.source_time_ns = info.source_timestamp.to_ns();
        from_wire(wire, s.sample);
        batch.push_back(std::move(s));
      }
      bus_.deliver_batch(in_source_order(batch));
    }

   private:
    FastBus& bus_;
  };

  struct Writer {
    dds::DataWriter* writer = nullptr;
    std::mutex mutex;  // one write at a time per writer: source times follow the order
    std::int64_t last_source_time_ns = 0;
  };

  struct Endpoint {
    dds::TypeSupport type;
    dds::Topic* topic = nullptr;
    // One, or one per turbine (slot order) for a per_turbine() topic.
    std::vector<dds::DataReader*> readers;
    std::vector<std::unique_ptr<Writer>> writers;
    std::unique_ptr<dds::DataReaderListener> listener;
  };

  // A turbine's publisher (subscriber): partitions {"", farm.turbine.<id>} ({farm.turbine.<id>}),
  // shared by its per-turbine topics, made on first use (under the endpoint mutex).
  dds::Publisher* turbine_publisher(std::size_t slot) {
    if (turbine_publishers_.empty()) turbine_publishers_.resize(options().turbines.size());
    auto& pub = turbine_publishers_[slot];
    if (pub == nullptr) {
      dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
      q.partition().push_back("");
      q.partition().push_back(turbine_partition(options().turbines[slot]).c_str());
      pub = participant_->create_publisher(q);
      if (pub == nullptr) throw std::runtime_error("Fast DDS: cannot create a turbine's publisher");
    }
    return pub;
  }
  // The publisher of a per-turbine topic's writer on a bus without turbines: partitions
  // {"", farm.turbine.*}, so its samples reach every reader (bus.h), made on first use.
  dds::Publisher* every_turbine_publisher() {
    if (every_turbine_publisher_ == nullptr) {
      dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
      q.partition().push_back("");
      q.partition().push_back(kEveryTurbinePartition);
      every_turbine_publisher_ = participant_->create_publisher(q);
      if (every_turbine_publisher_ == nullptr)
        throw std::runtime_error("Fast DDS: cannot create the every-turbine publisher");
    }
    return every_turbine_publisher_;
  }
  dds::Subscriber* turbine_subscriber(std::size_t slot) {
    if (turbine_subscribers_.empty()) turbine_subscribers_.resize(options().turbines.size());
    auto& sub = turbine_subscribers_[slot];
    if (sub == nullptr) {
      dds::SubscriberQos q = dds::SUBSCRIBER_QOS_DEFAULT;
      q.partition().push_back(turbine_partition(options().turbines[slot]).c_str());
      sub = participant_->create_subscriber(q);
      if (sub == nullptr) {
        throw std::runtime_error("Fast DDS: cannot create a turbine's subscriber");
      }
    }
    return sub;
  }

  template <class T>
  void make_topic() {
    auto& e = endpoints_[topic_index(topic_of<T>)];
    e.type = dds::TypeSupport(new typename Wire<T>::Support());
    if (e.type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS: cannot register type " + e.type.get_type_name());
    }
    e.topic = participant_->create_topic(std::string(topic_name(topic_of<T>)),
                                         e.type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (e.topic == nullptr) {
      throw std::runtime_error("Fast DDS: cannot create topic " +
                               std::string(topic_name(topic_of<T>)));
    }
    e.listener = std::make_unique<Listener<T>>(*this);
  }

  template <class T>
  bool write_one(const T& sample, std::size_t slot) {
    auto& w = *endpoints_[topic_index(topic_of<T>)].writers[slot];
    typename Wire<T>::Type wire;
    to_wire(sample, wire);
    std::lock_guard lock(w.mutex);
    const std::int64_t t = monotonic_source_time_ns(w.last_source_time_ns);
    const eprosima::fastrtps::Time_t stamp(static_cast<std::int32_t>(t / 1000000000),
                                           static_cast<std::uint32_t>(t % 1000000000));
    const auto rc = w.writer->write_w_timestamp(&wire, dds::HANDLE_NIL, stamp);
    // The keep-all history is full and the writer never waits (kWriteBlocking): nothing was
    // sent, QueuedBus retries.
    if (rc == ReturnCode_t::RETCODE_TIMEOUT) return false;
    if (rc != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS: publish on " + std::string(topic_name(topic_of<T>)) +
                               " failed (" + rc_text(rc) + ")");
    }
    return true;
  }

  // Deletes every entity (waiting for running listeners) before the queues go away.
  void destroy() noexcept {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  const bool large_receive_buffers_ = receive_buffer_granted(kSocketReceiveBufferBytes);
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::vector<dds::Publisher*> turbine_publishers_;    // by slot; null until used
  std::vector<dds::Subscriber*> turbine_subscribers_;  // by slot; null until used
  dds::Publisher* every_turbine_publisher_ = nullptr;  // null until used
  std::array<Endpoint, kTopicCount> endpoints_;
};

}  // namespace

std::unique_ptr<Bus> make_fast_bus(const BusOptions& options) {
  // Also what links the thread-id cache into every program with this adapter.
  static std::atomic<bool> warned{false};
  if (!thread_id_cache_in_use() && !warned.exchange(true)) {
    spdlog::warn(
        "Fast DDS: syscall() is libc's in this program, not the thread-id cache, so every "
        "sample received costs eight gettid system calls (transport/detail/thread_id_cache.h)");
  }
  return std::make_unique<FastBus>(options);
}

}  // namespace farm::transport::detail
