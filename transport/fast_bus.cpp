// The Fast DDS 2.9 adapter (DCPS C++ API, types from fastddsgen: ::farm::<Struct>).
//
// One DomainParticipant per bus, configured in code from BusOptions (network.h): no XML profile
// and no environment variable changes what a run does (the QoS objects are built from the
// library's constants, which the XML default profile does not touch). Readers take inside
// on_data_available (the listener runs on Fast's receive threads; it only converts and queues),
// which also saves a thread hand-off per hop.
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
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fast/farm_wire.h"
#include "transport/detail/adapters.h"
#include "transport/detail/network.h"
#include "transport/detail/qos.h"
#include "transport/detail/queued_bus.h"
#include "transport/detail/thread_id_cache.h"
#include "transport/security/vendor_security.h"

namespace farm::transport::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// The plain structs <-> the generated types: fast_wire::Wire<T>, to_wire() and from_wire() are
// generated from farm.idl (idl/generate.py, "fast/farm_wire.h").
using fast_wire::from_wire;
using fast_wire::to_wire;
using fast_wire::Wire;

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
  if (o.network == Network::kLoopback) {
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    // Discovery on 127.0.0.1 only: a unicast metatraffic locator of its own (port 0: the
    // participant index's, as by default) and none for multicast, which lo cannot carry; by
    // default Fast DDS also listens on the SPDP multicast group.
    Locator_t metatraffic;
    IPLocator::setIPv4(metatraffic, "127.0.0.1");
    metatraffic.port = 0;
    pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(metatraffic);
  }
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
  if (o.security) {
    for (const auto& [name, value] : fast_security_properties(*o.security))
      pq.properties().properties().emplace_back(name, value);
  }
  return pq;
}

// An RTPS GUID as writer_id.h has it: the prefix, then the entity id (key, then kind).
WriterId writer_id(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WriterId id;
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, id.participant.begin());
  std::copy(guid.entityId.value, guid.entityId.value + 4, id.entity.begin());
  return id;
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
      throw std::runtime_error(
          "Fast DDS: cannot create a participant in domain " + std::to_string(options.domain_id) +
          (options.security ? " with the security files of '" + options.security->participant + "'"
                            : std::string()));
    }
    try {
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      if (publisher_ == nullptr || subscriber_ == nullptr) {
        throw std::runtime_error("Fast DDS: cannot create a publisher or subscriber");
      }
      Messages::for_each([this](auto type) { make_topic<typename decltype(type)::type>(); });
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
    std::size_t sum = 0;
    for (const auto* r : endpoints_[topic_index(topic)].readers) {
      dds::SubscriptionMatchedStatus st;
      r->get_subscription_matched_status(st);
      fewest = std::min(fewest, static_cast<std::size_t>(st.current_count));
      sum += static_cast<std::size_t>(st.current_count);
    }
    return sums_matched_writers(topic) ? sum : fewest;
  }
  ParticipantId local_participant() const override {
    return writer_id(participant_->guid()).participant;
  }
  // The participants whose Announce writers the Announce reader has matched (counted in its
  // listener: Fast DDS 2.9's DataReader::get_matched_publications does not list them).
  bool participant_alive(const ParticipantId& id) const override {
    std::lock_guard lock(announcers_mutex_);
    return announcers_.count(id) > 0;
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
      dds::Subscriber* sub = per_turbine(topic)           ? turbine_subscriber(slot)
                             : reads_every_turbine(topic) ? every_turbine_subscriber()
                                                          : subscriber_;
      const dds::StatusMask mask = topic == Topic::kAnnounce
                                       ? dds::StatusMask::data_available()
                                             << dds::StatusMask::subscription_matched()
                                       : dds::StatusMask::data_available();
      e.listeners.push_back(e.make_listener(*this, slot));
      auto* reader = sub->create_datareader(e.topic, reader_qos(topic, options().real_time),
                                            e.listeners.back().get(), mask);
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
    Listener(FastBus& bus, std::size_t slot) : bus_(bus), slot_(slot) {}
    void on_subscription_matched(dds::DataReader* /*reader*/,
                                 const dds::SubscriptionMatchedStatus& info) override {
      if constexpr (std::is_same_v<T, Announce>) {
        const auto id =
            writer_id(eprosima::fastrtps::rtps::iHandle2GUID(info.last_publication_handle));
        std::lock_guard lock(bus_.announcers_mutex_);
        if (info.current_count_change > 0) {
          bus_.announcers_.insert(id.participant);
        } else if (info.current_count_change < 0) {
          if (auto it = bus_.announcers_.find(id.participant); it != bus_.announcers_.end())
            bus_.announcers_.erase(it);
        }
      }
    }
    void on_data_available(dds::DataReader* reader) override {
      typename Wire<T>::Type wire;
      dds::SampleInfo info;
      std::vector<Stamped<T>> batch;
      while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;  // instance-state changes are never a signal
        Stamped<T> s;
        s.source_time_ns = info.source_timestamp.to_ns();
        s.writer = writer_id(info.sample_identity.writer_guid());
        from_wire(wire, s.sample);
        batch.push_back(std::move(s));
      }
      if (bus_.per_turbine(topic_of<T>)) bus_.keep_own_turbine(batch, slot_);
      bus_.deliver_batch(in_source_order(batch));
    }

   private:
    FastBus& bus_;
    const std::size_t slot_;  // the reader's (per-turbine readers: its turbine's index)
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
    // One listener per reader (slot order), made by make_listener(slot).
    std::unique_ptr<dds::DataReaderListener> (*make_listener)(FastBus&, std::size_t) = nullptr;
    std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;
  };

  // A turbine's publisher (subscriber): partitions {"", farm.turbine.<id>} ({farm.turbine.<id>}),
  // shared by its per-turbine topics, made on first use (under the endpoint mutex).
  dds::Publisher* turbine_publisher(std::size_t slot) {
    if (turbine_publishers_.empty()) turbine_publishers_.resize(options().turbines.size());
    auto& pub = turbine_publishers_[slot];
    if (pub == nullptr) {
      dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
      for (const auto& name :
           turbine_writer_partitions(options().security.has_value(), options().turbines[slot]))
        q.partition().push_back(name.c_str());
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
  // A secured bus's subscriber of every turbine's partition (reads_every_turbine), made on first
  // use.
  dds::Subscriber* every_turbine_subscriber() {
    if (every_turbine_subscriber_ == nullptr) {
      dds::SubscriberQos q = dds::SUBSCRIBER_QOS_DEFAULT;
      q.partition().push_back(kEveryTurbinePartition);
      every_turbine_subscriber_ = participant_->create_subscriber(q);
      if (every_turbine_subscriber_ == nullptr)
        throw std::runtime_error("Fast DDS: cannot create the every-turbine subscriber");
    }
    return every_turbine_subscriber_;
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
    e.make_listener = [](FastBus& bus,
                         std::size_t slot) -> std::unique_ptr<dds::DataReaderListener> {
      return std::make_unique<Listener<T>>(bus, slot);
    };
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

  // Deletes every entity (waiting for running listeners) before the queues go away, once the
  // reliable readers have acknowledged what the writers wrote (at most kWriterLinger in all):
  // Fast DDS discards the unacknowledged samples of a deleted writer.
  void destroy() noexcept {
    if (participant_ == nullptr) return;
    const auto linger_end = std::chrono::steady_clock::now() + kWriterLinger;
    const auto wait_acknowledged = [&](dds::Publisher* pub) {
      const auto left = linger_end - std::chrono::steady_clock::now();
      if (pub == nullptr || left <= std::chrono::nanoseconds::zero()) return;
      const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      pub->wait_for_acknowledgments(
          eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left_ns / 1000000000),
                                         static_cast<std::uint32_t>(left_ns % 1000000000)));
    };
    for (dds::Publisher* pub : turbine_publishers_) wait_acknowledged(pub);
    wait_acknowledged(publisher_);
    wait_acknowledged(every_turbine_publisher_);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  const bool large_receive_buffers_ = receive_buffer_granted(kSocketReceiveBufferBytes);
  mutable std::mutex announcers_mutex_;
  std::multiset<ParticipantId> announcers_;  // guarded by announcers_mutex_
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::vector<dds::Publisher*> turbine_publishers_;      // by slot; null until used
  std::vector<dds::Subscriber*> turbine_subscribers_;    // by slot; null until used
  dds::Publisher* every_turbine_publisher_ = nullptr;    // null until used
  dds::Subscriber* every_turbine_subscriber_ = nullptr;  // null until used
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
