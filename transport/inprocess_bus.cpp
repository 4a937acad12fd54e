// The in-process adapter: a process-local broker per domain id. It mirrors what the DDS adapters
// do (reliable delivery to every subscribed bus of the domain, this one included; transient-local
// run control replayed to late subscribers, the latest per instance and writer, in publish
// order; volatile per-step data; the per-turbine partitions of BusOptions::turbines, with the
// same matching and the same matched counts as the DDS endpoints) without threads or sockets:
// publish() delivers synchronously.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "transport/detail/adapters.h"
#include "transport/detail/queued_bus.h"

namespace farm::transport::detail {
namespace {

using AnySample = Messages::Apply<std::variant>;

// The bits of a @key field (farm.idl allows them on integers, booleans and enums only).
template <class M>
std::uint64_t key_bits(M value) {
  if constexpr (std::is_same_v<M, bool>) {
    return value ? 1 : 0;
  } else if constexpr (std::is_enum_v<M>) {
    return key_bits(static_cast<std::underlying_type_t<M>>(value));
  } else {
    return static_cast<std::make_unsigned_t<M>>(value);
  }
}

// The width of T's @key fields together, in bits.
template <class T>
constexpr std::size_t key_width() {
  std::size_t bits = 0;
  for_each_field<T>([&](const auto& field) {
    if (field.key) bits += 8 * sizeof(typename std::remove_cvref_t<decltype(field)>::Type);
  });
  return bits;
}

// The DDS instance a sample belongs to, for keep-last-1 of run control: its @key fields
// (farm.idl) side by side; 0 for a type without keys (one instance).
std::uint64_t instance_key(const AnySample& sample) {
  return std::visit(
      [](const auto& s) {
        using T = std::remove_cvref_t<decltype(s)>;
        static_assert(key_width<T>() <= 64, "the keys of a run-control type fit in 64 bits");
        std::uint64_t key = 0;
        for_each_field<T>([&](const auto& field) {
          using M = typename std::remove_cvref_t<decltype(field)>::Type;
          if constexpr (std::is_integral_v<M> || std::is_enum_v<M>) {
            // In two halves: a shift by the whole width of `key` (a 64-bit key) is undefined.
            if (field.key)
              key = ((key << (4 * sizeof(M))) << (4 * sizeof(M))) | key_bits(s.*(field.member));
          }
        });
        return key;
      },
      sample);
}

class InProcessBus;

class Broker {
 public:
  static std::shared_ptr<Broker> for_domain(int domain_id) {
    static std::mutex registry_mutex;
    static std::map<int, std::weak_ptr<Broker>> registry;
    std::lock_guard lock(registry_mutex);
    auto& slot = registry[domain_id];
    auto broker = slot.lock();
    if (!broker) {
      broker = std::make_shared<Broker>();
      slot = broker;
    }
    return broker;
  }

  void add_reader(Topic topic, InProcessBus* bus);
  void add_writer(Topic topic, InProcessBus* bus) {
    std::lock_guard lock(mutex_);
    writers_[topic_index(topic)].push_back(bus);
  }
  void remove(InProcessBus* bus) {
    std::lock_guard lock(mutex_);
    for (auto& list : readers_) std::erase(list, bus);
    for (auto& list : writers_) std::erase(list, bus);
    for (auto& kept : kept_) std::erase_if(kept, [bus](const Kept& k) { return k.writer == bus; });
  }
  void publish(Topic topic, InProcessBus* writer, AnySample sample);
  bool has_writer(Topic topic, const ParticipantId& id);
  // What discovery would report for `bus`'s writer (reader) of `topic`, per-turbine partitions
  // included (bus.h, BusOptions::turbines).
  std::size_t readers(Topic topic, const InProcessBus* writer);
  std::size_t writers(Topic topic, const InProcessBus* reader);

 private:
  struct Kept {
    InProcessBus* writer;
    std::uint64_t key;
    AnySample sample;
  };
  std::mutex mutex_;  // held while delivering: a publish reaches every reader before the next
  std::array<std::vector<InProcessBus*>, kTopicCount> readers_;
  std::array<std::vector<InProcessBus*>, kTopicCount> writers_;
  std::array<std::vector<Kept>, kTopicCount> kept_;  // transient-local history, publish order
};

class InProcessBus final : public QueuedBus {
 public:
  explicit InProcessBus(const BusOptions& options)
      : QueuedBus(options), broker_(Broker::for_domain(options.domain_id)) {
    // A prefix of its own: 0xff (no DDS vendor's), the process id, a counter of buses.
    static std::atomic<std::uint32_t> buses{0};
    const std::uint32_t pid = static_cast<std::uint32_t>(::getpid());
    const std::uint32_t n = ++buses;
    id_[0] = 0xff;
    for (int i = 0; i < 4; ++i) {
      id_[4 + i] = static_cast<std::uint8_t>(pid >> (24 - 8 * i));
      id_[8 + i] = static_cast<std::uint8_t>(n >> (24 - 8 * i));
    }
  }
  ~InProcessBus() override { broker_->remove(this); }

  // Partitions of a per-turbine topic: this bus's endpoints are in its turbines' partitions
  // (writers also in the default one), or in the default partition only.
  bool partitioned(Topic topic) const { return per_turbine(topic); }
  bool lists(std::uint16_t turbine_id) const {
    for (auto id : options().turbines)
      if (id == turbine_id) return true;
    return false;
  }
  // Whether a sample of `topic` for `turbine_id` from `writer` reaches this bus's reader. Once
  // per bus, where DDS delivers a sample of a writer without turbines once per listed turbine's
  // reader (bus.h).
  bool receives(Topic topic, const InProcessBus& writer, std::uint16_t turbine_id) const {
    if (!is_per_turbine(topic)) return true;
    if (!partitioned(topic)) return true;         // the default partition: every writer is in it
    if (!writer.partitioned(topic)) return true;  // its farm.turbine.* matches every turbine
    return lists(turbine_id);
  }

  void receive(const AnySample& sample, const WriterId& writer) {
    std::visit([&](const auto& s) { deliver_one(s, writer); }, sample);
  }
  // This bus's writer of `topic`: the bus's prefix, the topic's index as the entity.
  WriterId writer_id(Topic topic) const {
    WriterId w;
    w.participant = id_;
    w.entity[3] = static_cast<std::uint8_t>(topic_index(topic));
    return w;
  }

  ParticipantId local_participant() const override { return id_; }
  bool participant_alive(const ParticipantId& id) const override {
    return has_reader(Topic::kAnnounce) && broker_->has_writer(Topic::kAnnounce, id);
  }

  std::size_t matched_readers(Topic topic) const override {
    return has_writer(topic) ? broker_->readers(topic, this) : 0;
  }
  std::size_t matched_writers(Topic topic) const override {
    return has_reader(topic) ? broker_->writers(topic, this) : 0;
  }
  bool wait_acknowledged(Topic /*topic*/, std::chrono::nanoseconds /*timeout*/) override {
    return true;  // publish() delivered to every reader before it returned
  }

 protected:
  void create_reader(Topic topic) override { broker_->add_reader(topic, this); }
  void create_writer(Topic topic) override { broker_->add_writer(topic, this); }
  // The publisher's thread delivers.
  bool receives_on_own_thread() const override { return false; }

  bool write(SampleRef sample, std::size_t /*slot*/, bool /*send_now*/) override {
    std::visit(
        [this](const auto* s) {
          using T = std::remove_cvref_t<decltype(*s)>;
          broker_->publish(topic_of<T>, this, AnySample{*s});
        },
        sample);
    return true;  // the queues are unbounded: never full
  }

 private:
  std::shared_ptr<Broker> broker_;
  ParticipantId id_{};
};

void Broker::add_reader(Topic topic, InProcessBus* bus) {
  std::lock_guard lock(mutex_);
  const auto i = topic_index(topic);
  readers_[i].push_back(bus);
  for (const auto& k : kept_[i]) bus->receive(k.sample, k.writer->writer_id(topic));  // replay
}

// The turbine of a per-turbine sample (is_per_turbine): its turbine_id; 0 for a type without one.
std::uint16_t turbine_of(const AnySample& sample) {
  return std::visit(
      [](const auto& s) -> std::uint16_t {
        if constexpr (requires { s.turbine_id; }) {
          return s.turbine_id;
        } else {
          return 0;
        }
      },
      sample);
}

std::size_t Broker::readers(Topic topic, const InProcessBus* writer) {
  std::lock_guard lock(mutex_);
  const auto& readers = readers_[topic_index(topic)];
  if (!is_per_turbine(topic)) return readers.size();
  if (!writer->partitioned(topic)) {  // {"", farm.turbine.*}: every reader of every bus
    std::size_t n = 0;
    for (const auto* r : readers) n += r->partitioned(topic) ? r->options().turbines.size() : 1;
    return n;
  }
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (auto id : writer->options().turbines) {
    std::size_t n = 0;
    for (const auto* r : readers) n += r->receives(topic, *writer, id);
    fewest = std::min(fewest, n);
  }
  return fewest;
}

std::size_t Broker::writers(Topic topic, const InProcessBus* reader) {
  std::lock_guard lock(mutex_);
  const auto& writers = writers_[topic_index(topic)];
  if (!is_per_turbine(topic)) return writers.size();
  if (!reader->partitioned(topic)) {  // matches every writer: one per turbine of a partitioned bus
    std::size_t n = 0;
    for (const auto* w : writers) n += w->partitioned(topic) ? w->options().turbines.size() : 1;
    return n;
  }
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (auto id : reader->options().turbines) {
    std::size_t n = 0;
    for (const auto* w : writers) n += w->partitioned(topic) ? w->lists(id) : 1;
    fewest = std::min(fewest, n);
  }
  return fewest;
}

bool Broker::has_writer(Topic topic, const ParticipantId& id) {
  std::lock_guard lock(mutex_);
  for (const auto* w : writers_[topic_index(topic)])
    if (w->local_participant() == id) return true;
  return false;
}

void Broker::publish(Topic topic, InProcessBus* writer, AnySample sample) {
  std::lock_guard lock(mutex_);
  const auto i = topic_index(topic);
  const std::uint16_t turbine = turbine_of(sample);
  for (auto* reader : readers_[i])
    if (reader->receives(topic, *writer, turbine))
      reader->receive(sample, writer->writer_id(topic));
  if (is_run_control(topic)) {
    const std::uint64_t key = instance_key(sample);
    std::erase_if(kept_[i], [&](const Kept& k) { return k.writer == writer && k.key == key; });
    kept_[i].push_back(Kept{writer, key, std::move(sample)});
  }
}

}  // namespace

std::unique_ptr<Bus> make_inprocess_bus(const BusOptions& options) {
  return std::make_unique<InProcessBus>(options);
}

}  // namespace farm::transport::detail
