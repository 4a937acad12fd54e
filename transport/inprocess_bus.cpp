// The in-process adapter: a process-local broker per domain id. It mirrors what the DDS adapters
// do (reliable delivery to every subscribed bus of the domain, this one included; transient-local
// run control replayed to late subscribers, the latest per instance and writer, in publish
// order; volatile per-step data) without threads or sockets: publish() delivers synchronously.
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <variant>
#include <vector>

#include "transport/detail/adapters.h"
#include "transport/detail/queued_bus.h"

namespace farm::transport::detail {
namespace {

using AnySample =
    std::variant<TurbineMeasurement, TurbineCommand, TurbineStatus, FarmReference, PlantTruth,
                 TurbineTrim, FarmStatus, Announce, Start, Stop, ParticipantReport>;

// The DDS instance a sample belongs to (its key fields), for keep-last-1 of run control.
long instance_key(const AnySample& s) {
  if (const auto* a = std::get_if<Announce>(&s)) {
    return (static_cast<long>(a->role) << 16) | a->turbine_id;
  }
  if (const auto* p = std::get_if<ParticipantReport>(&s)) {
    return (static_cast<long>(p->role) << 16) | p->turbine_id;
  }
  return 0;  // Start and Stop have no key: one instance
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
  std::size_t readers(Topic topic) {
    std::lock_guard lock(mutex_);
    return readers_[topic_index(topic)].size();
  }
  std::size_t writers(Topic topic) {
    std::lock_guard lock(mutex_);
    return writers_[topic_index(topic)].size();
  }

 private:
  struct Kept {
    InProcessBus* writer;
    long key;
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
      : QueuedBus(options), broker_(Broker::for_domain(options.domain_id)) {}
  ~InProcessBus() override { broker_->remove(this); }

  void receive(const AnySample& sample) {
    std::visit([this](const auto& s) { deliver_one(s); }, sample);
  }

  std::size_t matched_readers(Topic topic) const override {
    return has_writer(topic) ? broker_->readers(topic) : 0;
  }
  std::size_t matched_writers(Topic topic) const override {
    return has_reader(topic) ? broker_->writers(topic) : 0;
  }

 protected:
  void create_reader(Topic topic) override { broker_->add_reader(topic, this); }
  void create_writer(Topic topic) override { broker_->add_writer(topic, this); }
  void write(SampleRef sample) override {
    std::visit(
        [this](const auto* s) {
          using T = std::remove_cvref_t<decltype(*s)>;
          broker_->publish(topic_of<T>, this, AnySample{*s});
        },
        sample);
  }

 private:
  std::shared_ptr<Broker> broker_;
};

void Broker::add_reader(Topic topic, InProcessBus* bus) {
  std::lock_guard lock(mutex_);
  const auto i = topic_index(topic);
  readers_[i].push_back(bus);
  for (const auto& k : kept_[i]) bus->receive(k.sample);  // transient-local replay
}

void Broker::publish(Topic topic, InProcessBus* writer, AnySample sample) {
  std::lock_guard lock(mutex_);
  const auto i = topic_index(topic);
  for (auto* reader : readers_[i]) reader->receive(sample);
  if (is_run_control(topic)) {
    const long key = instance_key(sample);
    std::erase_if(kept_[i], [&](const Kept& k) { return k.writer == writer && k.key == key; });
    kept_[i].push_back(Kept{writer, key, std::move(sample)});
  }
}

}  // namespace

std::unique_ptr<Bus> make_inprocess_bus(const BusOptions& options) {
  return std::make_unique<InProcessBus>(options);
}

}  // namespace farm::transport::detail
