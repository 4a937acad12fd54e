// The Cyclone DDS 0.10 adapter (C API, types from idlc: C structs farm_<Struct>).
//
// The network configuration is generated from BusOptions (network.h) and passed to
// dds_create_domain(), so CYCLONEDDS_URI and configuration files do not change a run. One domain
// entity per domain id per process (a registry counts the buses using it); one participant per
// bus. Readers take inside the data-available listener, which only converts and queues.
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "cyclone/farm_wire.h"
#include "transport/detail/adapters.h"
#include "transport/detail/loopback_bind.h"
#include "transport/detail/network.h"
#include "transport/detail/qos.h"
#include "transport/detail/queued_bus.h"
#include "transport/security/vendor_security.h"

namespace farm::transport::detail {
namespace {

std::string rc_text(dds_return_t rc) {
  return dds_strretcode(rc);
}

// ---- domains: one per id and process, shared by every bus on it -------------------------------

class Domains {
 public:
  // `hint` ends the message if the domain cannot be created (what the configuration needs).
  static void acquire(int id, const std::string& config, const std::string& hint) {
    std::lock_guard lock(mutex());
    auto& domains = registry();
    if (auto it = domains.find(id); it != domains.end()) {
      if (it->second.config != config) {
        throw std::invalid_argument("Cyclone DDS: domain " + std::to_string(id) +
                                    " is already in use in this process with another network "
                                    "configuration");
      }
      ++it->second.users;
      return;
    }
    const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(id), config.c_str());
    if (domain < 0) {
      throw std::runtime_error("Cyclone DDS: cannot create domain " + std::to_string(id) + " (" +
                               rc_text(domain) + ")" + hint);
    }
    domains.emplace(id, Entry{domain, 1, config});
  }
  static void release(int id) noexcept {
    std::lock_guard lock(mutex());
    auto& domains = registry();
    auto it = domains.find(id);
    if (it == domains.end()) return;
    if (--it->second.users == 0) {
      dds_delete(it->second.domain);
      domains.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t domain;
    int users;
    std::string config;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<int, Entry>& registry() {
    static std::map<int, Entry> r;
    return r;
  }
};

// The plain structs <-> the generated types: cyclone_wire::Wire<T>, to_wire() and from_wire() are
// generated from farm.idl (idl/generate.py, "cyclone/farm_wire.h").
using cyclone_wire::from_wire;
using cyclone_wire::to_wire;
using cyclone_wire::Wire;

// ---- QoS --------------------------------------------------------------------------------------

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr endpoint_qos(Topic topic, bool writer, bool real_time) {
  const TopicQos q = topic_qos(topic, real_time);
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(
      qos.get(), DDS_RELIABILITY_RELIABLE,
      std::chrono::duration_cast<std::chrono::nanoseconds>(kWriteBlocking).count());
  dds_qset_durability(qos.get(),
                      q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const bool keep_all = writer ? q.writer_keep_all : q.reader_keep_all;
  dds_qset_history(qos.get(), keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   keep_all ? 1 : q.writer_depth);
  dds_qset_resource_limits(qos.get(), kMaxSamples, kMaxInstances, q.max_samples_per_instance);
  dds_qset_destination_order(qos.get(), DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  if (writer) {
    dds_qset_writer_data_lifecycle(qos.get(), false);
    if (q.transient_local) {
      // What a late joiner gets: Cyclone keeps durability_service.history for it (Fast DDS
      // keeps the writer history, which is the same here).
      dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.writer_depth, kMaxSamples,
                                  kMaxInstances, q.max_samples_per_instance);
    }
  }
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

// ---- the bus ----------------------------------------------------------------------------------

class CycloneBus final : public QueuedBus {
 public:
  explicit CycloneBus(const BusOptions& options) : QueuedBus(options) {
    std::string hint;
    if (options.participant_index != kAutoParticipantIndex) {
      const int port = discovery_port(options.domain_id, options.participant_index);
      hint = ": participant index " + std::to_string(options.participant_index) +
             " needs UDP ports " + std::to_string(port) + " and " + std::to_string(port + 1) +
             ", which another process may hold";
    }
    {
      // Loopback: the domain's receive sockets on 127.0.0.1, not on every address
      // (loopback_bind.h).
      if (options.network == Network::kLoopback && !loopback_bind_in_use()) {
        throw std::logic_error(
            "Cyclone DDS: this program does not export the loopback bind() "
            "(transport/detail/loopback_bind.h), so a loopback bus would listen on every address");
      }
      const LoopbackBindScope loopback(options.network == Network::kLoopback);
      Domains::acquire(options.domain_id, cyclone_config_xml(options), hint);
      QosPtr pq(dds_create_qos());
      dds_qset_entity_name(pq.get(), options.participant_name.c_str());
      if (options.security) {
        for (const auto& [name, value] : cyclone_security_properties(*options.security))
          dds_qset_prop(pq.get(), name.c_str(), value.c_str());
      }
      participant_ =
          dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), pq.get(), nullptr);
    }
    if (participant_ < 0) {
      const auto rc = participant_;
      Domains::release(options.domain_id);
      throw std::runtime_error(
          "Cyclone DDS: cannot create a participant in domain " +
          std::to_string(options.domain_id) + " (" + rc_text(rc) + ")" +
          (options.security ? " with the security files of '" + options.security->participant + "'"
                            : std::string()));
    }
    dds_guid_t guid{};
    if (dds_get_guid(participant_, &guid) == DDS_RETCODE_OK)
      std::copy(guid.v, guid.v + 12, local_.begin());
    try {
      // Secured, a topic is made with its first reader or writer: access control refuses to make
      // a topic that the participant's permissions neither publish nor subscribe.
      Messages::for_each([this, &options](auto type) {
        using T = typename decltype(type)::type;
        endpoints_[topic_index(topic_of<T>)].make_topic = &CycloneBus::make_topic<T>;
        if (!options.security) make_topic<T>();
      });
      for (Topic t : kAllTopics) {
        if (endpoints_[topic_index(t)].make_topic == nullptr) {
          throw std::logic_error("Cyclone DDS: no topic made for " + std::string(topic_name(t)));
        }
      }
    } catch (...) {
      destroy();
      throw;
    }
  }
  ~CycloneBus() override { destroy(); }

  std::size_t matched_readers(Topic topic) const override {
    if (!has_writer(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      dds_publication_matched_status_t st{};
      if (dds_get_publication_matched_status(w->writer, &st) < 0) return 0;
      fewest = std::min<std::size_t>(fewest, st.current_count);
    }
    return fewest;
  }
  std::size_t matched_writers(Topic topic) const override {
    if (!has_reader(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    std::size_t sum = 0;
    for (const dds_entity_t r : endpoints_[topic_index(topic)].readers) {
      dds_subscription_matched_status_t st{};
      if (dds_get_subscription_matched_status(r, &st) < 0) return 0;
      fewest = std::min<std::size_t>(fewest, st.current_count);
      sum += st.current_count;
    }
    return sums_matched_writers(topic) ? sum : fewest;
  }
  ParticipantId local_participant() const override { return local_; }
  bool participant_alive(const ParticipantId& id) const override {
    if (!has_reader(Topic::kAnnounce)) return false;
    const dds_entity_t reader = endpoints_[topic_index(Topic::kAnnounce)].readers.front();
    std::vector<dds_instance_handle_t> handles(64);
    dds_return_t n = dds_get_matched_publications(reader, handles.data(), handles.size());
    if (n > static_cast<dds_return_t>(handles.size())) {
      handles.resize(static_cast<std::size_t>(n));
      n = dds_get_matched_publications(reader, handles.data(), handles.size());
    }
    for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(handles.size()); ++i) {
      const WriterId w =
          const_cast<CycloneBus*>(this)->writer_of(reader, handles[static_cast<std::size_t>(i)]);
      if (w.participant == id) return true;
    }
    return false;
  }
  bool wait_acknowledged(Topic topic, std::chrono::nanoseconds timeout) override {
    if (!has_writer(topic)) return true;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      const auto left = std::max<std::chrono::nanoseconds>(
          deadline - std::chrono::steady_clock::now(), std::chrono::nanoseconds::zero());
      if (dds_wait_for_acks(w->writer, static_cast<dds_duration_t>(left.count())) != DDS_RETCODE_OK)
        return false;
    }
    return true;
  }

 protected:
  void create_reader(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    if (e.topic == 0) (this->*e.make_topic)();
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      const dds_entity_t parent = per_turbine(topic)           ? turbine_subscriber(slot)
                                  : reads_every_turbine(topic) ? every_turbine_subscriber()
                                                               : participant_;
      reader_contexts_.push_back({this, slot});
      dds_listener_t* listener = dds_create_listener(&reader_contexts_.back());
      dds_lset_data_available(listener, e.on_data_available);
      // A writer's GUID is looked up when the reader matches it, before its first sample, so
      // that a sample of a writer deleted right after it wrote (a failing participant's Stop)
      // still has its writer.
      dds_lset_subscription_matched(listener, &CycloneBus::on_subscription_matched);
      const dds_entity_t reader = dds_create_reader(
          parent, e.topic, endpoint_qos(topic, false, options().real_time).get(), listener);
      dds_delete_listener(listener);  // the reader keeps a copy
      if (reader < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the reader of " +
                                 std::string(topic_name(topic)) + " (" + rc_text(reader) + ")");
      }
      e.readers.push_back(reader);
    }
  }
  void create_writer(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    if (e.topic == 0) (this->*e.make_topic)();
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      const dds_entity_t parent = per_turbine(topic)      ? turbine_publisher(slot)
                                  : is_per_turbine(topic) ? every_turbine_publisher()
                                                          : participant_;
      auto w = std::make_unique<Writer>();
      w->writer = dds_create_writer(parent, e.topic,
                                    endpoint_qos(topic, true, options().real_time).get(), nullptr);
      if (w->writer < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the writer of " +
                                 std::string(topic_name(topic)) + " (" + rc_text(w->writer) + ")");
      }
      e.writers.push_back(std::move(w));
    }
  }
  // The data-available listener runs on Cyclone's receive thread.
  bool receives_on_own_thread() const override { return true; }

  bool write(SampleRef sample, std::size_t slot, bool send_now) override {
    return std::visit(
        [this, slot, send_now](const auto* s) { return write_one(*s, slot, send_now); }, sample);
  }

 private:
  struct Writer {
    dds_entity_t writer = 0;
    std::mutex mutex;  // one write at a time per writer: source times follow the order
    std::int64_t last_source_time_ns = 0;
  };

  // A reader's listener argument: its bus and its slot (the turbine of a per-turbine reader).
  struct ReaderContext {
    CycloneBus* bus = nullptr;
    std::size_t slot = 0;
  };

  struct Endpoint {
    dds_entity_t topic = 0;
    // One, or one per turbine (slot order) for a per_turbine() topic.
    std::vector<dds_entity_t> readers;
    std::vector<std::unique_ptr<Writer>> writers;
    dds_on_data_available_fn on_data_available = nullptr;
    void (CycloneBus::*make_topic)() = nullptr;  // makes `topic` (at construction, or secured:
                                                 // with the first reader or writer)
  };

  // A turbine's publisher (subscriber): partitions {"", farm.turbine.<id>} ({farm.turbine.<id>}),
  // shared by its per-turbine topics, made on first use (under the endpoint mutex).
  dds_entity_t turbine_publisher(std::size_t slot) {
    if (turbine_publishers_.empty()) turbine_publishers_.resize(options().turbines.size(), 0);
    auto& pub = turbine_publishers_[slot];
    if (pub == 0) {
      const auto names =
          turbine_writer_partitions(options().security.has_value(), options().turbines[slot]);
      std::vector<const char*> partitions;
      for (const auto& n : names) partitions.push_back(n.c_str());
      QosPtr q(dds_create_qos());
      dds_qset_partition(q.get(), static_cast<uint32_t>(partitions.size()), partitions.data());
      pub = dds_create_publisher(participant_, q.get(), nullptr);
      if (pub < 0) {
        const auto rc = pub;
        pub = 0;
        throw std::runtime_error("Cyclone DDS: cannot create a turbine's publisher (" +
                                 rc_text(rc) + ")");
      }
    }
    return pub;
  }
  // The publisher of a per-turbine topic's writer on a bus without turbines: partitions
  // {"", farm.turbine.*}, so its samples reach every reader (bus.h), made on first use.
  dds_entity_t every_turbine_publisher() {
    if (every_turbine_publisher_ == 0) {
      const char* partitions[] = {"", kEveryTurbinePartition};
      QosPtr q(dds_create_qos());
      dds_qset_partition(q.get(), 2, partitions);
      const dds_entity_t pub = dds_create_publisher(participant_, q.get(), nullptr);
      if (pub < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the every-turbine publisher (" +
                                 rc_text(pub) + ")");
      }
      every_turbine_publisher_ = pub;
    }
    return every_turbine_publisher_;
  }
  // A secured bus's subscriber of every turbine's partition (reads_every_turbine), made on first
  // use.
  dds_entity_t every_turbine_subscriber() {
    if (every_turbine_subscriber_ == 0) {
      QosPtr q(dds_create_qos());
      dds_qset_partition1(q.get(), kEveryTurbinePartition);
      const dds_entity_t sub = dds_create_subscriber(participant_, q.get(), nullptr);
      if (sub < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the every-turbine subscriber (" +
                                 rc_text(sub) + ")");
      }
      every_turbine_subscriber_ = sub;
    }
    return every_turbine_subscriber_;
  }
  dds_entity_t turbine_subscriber(std::size_t slot) {
    if (turbine_subscribers_.empty()) turbine_subscribers_.resize(options().turbines.size(), 0);
    auto& sub = turbine_subscribers_[slot];
    if (sub == 0) {
      const std::string name = turbine_partition(options().turbines[slot]);
      QosPtr q(dds_create_qos());
      dds_qset_partition1(q.get(), name.c_str());
      sub = dds_create_subscriber(participant_, q.get(), nullptr);
      if (sub < 0) {
        const auto rc = sub;
        sub = 0;
        throw std::runtime_error("Cyclone DDS: cannot create a turbine's subscriber (" +
                                 rc_text(rc) + ")");
      }
    }
    return sub;
  }

  // Runs on Cyclone's delivery thread (or the writer's, for a local writer).
  template <class T>
  static void on_data_available(dds_entity_t reader, void* arg) {
    const auto* context = static_cast<const ReaderContext*>(arg);
    context->bus->take_all<T>(reader, context->slot);
  }
  static void on_subscription_matched(dds_entity_t reader,
                                      const dds_subscription_matched_status_t st, void* arg) {
    // The listener's argument is the reader's context (one per reader), as for data_available.
    if (st.current_count_change > 0)
      static_cast<const ReaderContext*>(arg)->bus->writer_of(reader, st.last_publication_handle);
  }

  // The GUID of the writer behind a publication handle of `reader` (writer_id.h), cached: a
  // handle names one writer for the life of the process. Unknown (all zero) if the reader has
  // not matched it, or no longer has.
  WriterId writer_of(dds_entity_t reader, dds_instance_handle_t handle) {
    {
      std::lock_guard lock(writers_mutex_);
      if (auto it = writer_guids_.find(handle); it != writer_guids_.end()) return it->second;
    }
    WriterId id;
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handle);
    if (ep == nullptr) return id;
    std::copy(ep->key.v, ep->key.v + 12, id.participant.begin());
    std::copy(ep->key.v + 12, ep->key.v + 16, id.entity.begin());
    dds_builtintopic_free_endpoint(ep);
    std::lock_guard lock(writers_mutex_);
    writer_guids_.emplace(handle, id);
    return id;
  }

  // Takes into buffers of this thread's own, not into a loan: dds_return_loan zeroes a loan whole,
  // every sample it can hold (ddsi_sertype_zero_samples over m_loan_size, upstream's dds_read.c),
  // so with a 64-sample loan each listener call swept 72 KiB to take one or two PlantRecords
  // (memset was 6 % of the recorder's receive thread, 0.1 % now). Every wire type is plain data
  // (bounded strings are inline arrays: nothing to free), so a buffer is reused as it is. A
  // listener nested in this thread's publish (local delivery) runs after the copy out.
  template <class T>
  void take_all(dds_entity_t reader, std::size_t slot) {
    using W = typename Wire<T>::Type;
    static_assert(std::is_trivially_copyable_v<W>, "a wire type with pointers needs a loan");
    constexpr int kChunk = 16;
    thread_local std::array<W, kChunk> samples;
    thread_local std::array<dds_sample_info_t, kChunk> infos;
    std::array<void*, kChunk> ptrs;
    for (int i = 0; i < kChunk; ++i)
      ptrs[static_cast<std::size_t>(i)] = &samples[static_cast<std::size_t>(i)];
    std::vector<Stamped<T>> batch;
    for (;;) {
      const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), kChunk, kChunk);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        if (!infos[u].valid_data) continue;  // instance-state changes are never a signal
        Stamped<T> s;
        s.source_time_ns = infos[u].source_timestamp;
        s.writer = writer_of(reader, infos[u].publication_handle);
        from_wire(samples[u], s.sample);
        batch.push_back(std::move(s));
      }
      if (n < kChunk) break;
    }
    if (per_turbine(topic_of<T>)) keep_own_turbine(batch, slot);
    deliver_batch(in_source_order(batch));
  }

  template <class T>
  void make_topic() {
    auto& e = endpoints_[topic_index(topic_of<T>)];
    const std::string name(topic_name(topic_of<T>));
    e.topic = dds_create_topic(participant_, Wire<T>::desc(), name.c_str(), nullptr, nullptr);
    if (e.topic < 0) {
      throw std::runtime_error("Cyclone DDS: cannot create topic " + name + " (" +
                               rc_text(e.topic) + ")");
    }
    e.on_data_available = &CycloneBus::on_data_available<T>;
  }

  // Every writer batches (Internal/WriteBatch, network.cpp): a write packs its sample into the
  // writer's pending RTPS message, and dds_write_flush sends that message. So a sample is sent at
  // the first write with `send_now`, or by a write that fails, which must not leave earlier
  // samples behind while the caller retries.
  template <class T>
  bool write_one(const T& sample, std::size_t slot, bool send_now) {
    auto& w = *endpoints_[topic_index(topic_of<T>)].writers[slot];
    typename Wire<T>::Type wire{};
    to_wire(sample, wire);
    std::lock_guard lock(w.mutex);
    const std::int64_t t = monotonic_source_time_ns(w.last_source_time_ns);
    const dds_return_t rc = dds_write_ts(w.writer, &wire, t);
    if (send_now || rc < 0) dds_write_flush(w.writer);
    // Unacknowledged data above the writer's high-water mark, and the writer never waits
    // (kWriteBlocking): nothing was sent, QueuedBus retries.
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    if (rc < 0) {
      throw std::runtime_error("Cyclone DDS: publish on " + std::string(topic_name(topic_of<T>)) +
                               " failed (" + rc_text(rc) + ")");
    }
    return true;
  }

  // Deletes the participant and everything in it (waiting for running listeners) before the
  // queues go away, then lets go of the domain.
  void destroy() noexcept {
    if (participant_ > 0) dds_delete(participant_);
    participant_ = 0;
    Domains::release(options().domain_id);
  }

  dds_entity_t participant_ = 0;
  ParticipantId local_{};
  mutable std::mutex writers_mutex_;
  std::unordered_map<dds_instance_handle_t, WriterId> writer_guids_;  // guarded by writers_mutex_
  std::vector<dds_entity_t> turbine_publishers_;                      // by slot; 0 until used
  std::vector<dds_entity_t> turbine_subscribers_;                     // by slot; 0 until used
  dds_entity_t every_turbine_publisher_ = 0;                          // 0 until used
  dds_entity_t every_turbine_subscriber_ = 0;                         // 0 until used
  std::deque<ReaderContext> reader_contexts_;                         // one per reader; never move
  std::array<Endpoint, kTopicCount> endpoints_;
};

}  // namespace

std::unique_ptr<Bus> make_cyclone_bus(const BusOptions& options) {
  return std::make_unique<CycloneBus>(options);
}

}  // namespace farm::transport::detail
