#pragma once
// QueuedBus: what the three adapters share. It owns the per-topic queues that take() empties and
// the condition variable that wait() sleeps on, validates samples before they are published,
// and creates each reader and writer once. An adapter supplies the endpoints and the write, and
// calls deliver_batch() or deliver_one() from its receive path (any thread) with the samples it
// took from the middleware. The DDS adapters take inside the vendor's data-available listener, so
// samples leave the middleware's cache as they arrive and reach the queue in arrival order.
#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <variant>
#include <vector>

#include "transport/bus.h"

namespace farm::transport::detail {

// A pointer to one sample of any topic (what an adapter's write() gets).
using transport::SampleRef;

// A received sample with its writer (writer_id.h) and the writer's source timestamp (ns since the
// epoch).
template <class T>
struct Stamped {
  std::int64_t source_time_ns = 0;
  WriterId writer;
  T sample;
};

// The middleware hands a batch out grouped by instance, not in publish order. Within one batch,
// a stable sort by source timestamp restores each writer's publish order: the DDS adapters stamp
// every write with a strictly increasing time per writer (monotonic_source_time_ns).
template <class T>
std::vector<Received<T>> in_source_order(std::vector<Stamped<T>>& batch) {
  // Most batches are one sample (a listener call per arrival); stable_sort would still allocate.
  if (batch.size() > 1) {
    std::stable_sort(batch.begin(), batch.end(), [](const Stamped<T>& a, const Stamped<T>& b) {
      return a.source_time_ns < b.source_time_ns;
    });
  }
  std::vector<Received<T>> out;
  out.reserve(batch.size());
  for (auto& s : batch) out.push_back({s.writer, std::move(s.sample)});
  return out;
}

// The wall-clock time to stamp a write with, strictly after `last` (updated) by at least 1 us:
// RTPS carries timestamps in 2^-32 s fractions, and a clock that steps back must not reorder a
// writer's samples.
std::int64_t monotonic_source_time_ns(std::int64_t& last);

inline std::size_t topic_index(Topic topic) {
  return static_cast<std::size_t>(topic);
}

// Throws std::invalid_argument if `value` (the field `structure`.`field`) is longer than
// `max_bytes` or holds a NUL.
void validate_string(const std::string& value, std::size_t max_bytes, std::string_view structure,
                     std::string_view field);

// Whether a value of type M holds a string (in itself, an array or a nested sample).
template <class M>
constexpr bool holds_string() {
  if constexpr (std::is_same_v<M, std::string>) {
    return true;
  } else if constexpr (is_message<M>) {
    bool any = false;
    for_each_field<M>([&](const auto& f) {
      any = any || holds_string<typename std::remove_cvref_t<decltype(f)>::Type>();
    });
    return any;
  } else if constexpr (requires { std::tuple_size<M>::value; }) {
    return holds_string<typename M::value_type>();
  } else {
    return false;
  }
}

// Throws std::invalid_argument if a string field of `sample` (at any depth) is longer than its
// bound in farm.idl or holds a NUL (validate_string). Nothing to do for a type without strings.
template <class T>
void validate_strings(const T& sample) {
  if constexpr (holds_string<T>()) {
    for_each_field<T>([&](const auto& field) {
      using M = typename std::remove_cvref_t<decltype(field)>::Type;
      const M& value = sample.*(field.member);
      if constexpr (std::is_same_v<M, std::string>) {
        validate_string(value, field.max_bytes, Schema<T>::name, field.name);
      } else if constexpr (is_message<M>) {
        validate_strings(value);
      } else if constexpr (requires { std::tuple_size<M>::value; }) {
        for (const auto& element : value) {
          if constexpr (std::is_same_v<typename M::value_type, std::string>) {
            validate_string(element, field.max_bytes, Schema<T>::name, field.name);
          } else if constexpr (is_message<typename M::value_type>) {
            validate_strings(element);
          }
        }
      }
    });
  }
}

class QueuedBus : public Bus {
 public:
  explicit QueuedBus(BusOptions options);

  const BusOptions& options() const final { return options_; }

  void subscribe(Topic topic) final;
  void advertise(Topic topic) final;

  WaitResult wait(std::chrono::nanoseconds timeout) final;
  WaitResult wait_ready(std::chrono::nanoseconds timeout, const std::function<void()>& drain,
                        const std::function<bool()>& ready) final;
  WaitResult act_when_ready(std::chrono::nanoseconds timeout, const std::function<void()>& drain,
                            const std::function<bool()>& ready,
                            const std::function<bool()>& act) final;
  void interrupt() final;

 protected:
  // Validates (validate_strings) and writes, waiting while the writer's history is full.
  void publish_sample(SampleRef sample) final {
    std::visit(
        [this](const auto* s) {
          validate_strings(*s);
          publish_ref(*s);
        },
        sample);
  }
  // Validates every sample, then writes them in order (nothing is sent if one is invalid).
  void publish_samples(SamplesRef samples) final {
    std::visit(
        [this](const auto* v) {
          for (const auto& s : *v) validate_strings(s);
          publish_refs(*v);
        },
        samples);
  }
  std::size_t take_samples(SampleOutRef out) final {
    return std::visit([this](auto* v) { return take_queue(*v); }, out);
  }
  std::size_t take_received(ReceivedOutRef out) final {
    return std::visit([this](auto* v) { return take_queue(*v); }, out);
  }

  // Called once per topic, under the endpoint mutex, before any write() for it. For a
  // per_turbine() topic, the adapter makes one reader (writer) per turbine of the options.
  virtual void create_reader(Topic topic) = 0;
  virtual void create_writer(Topic topic) = 0;
  // Called after create_writer(topic) for the sample's topic, with a validated sample. `slot`:
  // for a per_turbine() topic, the index of the sample's turbine in options().turbines (its
  // writer); 0 otherwise.
  // Returns false, having sent nothing, when the writer's history is full (it never waits:
  // kWriteBlocking); throws std::runtime_error for any other failure.
  // `send_now` false: more samples of this writer follow at once (Bus::publish_all), and the
  // adapter may keep this one packed until a write with `send_now` true. A write that returns
  // false first sends what it kept packed, so that nothing waits behind a full history.
  virtual bool write(SampleRef sample, std::size_t slot, bool send_now) = 0;
  // Whether deliver_batch()/deliver_one() are called on a thread of the middleware's own (the DDS
  // adapters), where act_when_ready() can act, or on the publisher's thread (in-process).
  virtual bool receives_on_own_thread() const = 0;

  // Whether `topic` is routed per turbine on this bus: a per-turbine topic (is_per_turbine) and
  // BusOptions::turbines set.
  // Secured (BusOptions::security), also TurbineCommand and TurbineStatus (is_turbine_output).
  bool per_turbine(Topic topic) const {
    return !options_.turbines.empty() &&
           (is_per_turbine(topic) || (options_.security && is_turbine_output(topic)));
  }
  // Secured without turbines (an observer, a monitor): the reader of a per-turbine topic is in
  // farm.turbine.* (a secured bus writes those only in their turbine's partition).
  bool reads_every_turbine(Topic topic) const {
    return options_.security && options_.turbines.empty() &&
           (is_per_turbine(topic) || is_turbine_output(topic));
  }
  // Whether matched_writers() of `topic` sums its per-turbine readers' matches instead of taking
  // the fewest: TurbineCommand and TurbineStatus, routed per turbine only on a secured bus, where
  // each turbine's reader matches its agent alone; the sum keeps the plain bus's count (every
  // agent's writer once), which the services wait for.
  bool sums_matched_writers(Topic topic) const {
    return options_.security && !options_.turbines.empty() && is_turbine_output(topic);
  }
  // Secured: drops what a per-turbine reader of `slot` got for another turbine. Permissions let
  // a participant write only in its own turbines' partitions, but the turbine_id is its to choose.
  template <class T>
  void keep_own_turbine(std::vector<Stamped<T>>& batch, std::size_t slot) const {
    if constexpr (kRoutable<T>) {
      if (!options_.security || slot >= options_.turbines.size()) return;
      const std::uint16_t id = options_.turbines[slot];
      const auto foreign = [id](const Stamped<T>& s) { return s.sample.turbine_id != id; };
      if (std::any_of(batch.begin(), batch.end(), foreign)) {
        warn_foreign_turbine(topic_of<T>, id);
        batch.erase(std::remove_if(batch.begin(), batch.end(), foreign), batch.end());
      }
    }
  }

  template <class T>
  using Queue = std::deque<Received<T>>;

  bool has_reader(Topic topic) const { return reader_[topic_index(topic)].load(); }
  bool has_writer(Topic topic) const { return writer_[topic_index(topic)].load(); }

  // Appends a batch (already in order) to the topic's queue and wakes wait(). Any thread.
  template <class T>
  void deliver_batch(std::vector<Received<T>>&& batch) {
    if (batch.empty()) return;
    {
      std::lock_guard lock(mutex_);
      auto& q = std::get<Queue<T>>(queues_);
      for (auto& s : batch) q.push_back(std::move(s));
      pending_ += batch.size();
    }
    wake_waiter();
  }
  template <class T>
  void deliver_one(const T& sample, const WriterId& writer) {
    {
      std::lock_guard lock(mutex_);
      std::get<Queue<T>>(queues_).push_back(Received<T>{writer, sample});
      ++pending_;
    }
    wake_waiter();
  }

 private:
  // The sample types whose topic can be routed per turbine (is_per_turbine, is_turbine_output).
  template <class T>
  static constexpr bool kRoutable =
      std::is_same_v<T, TurbineMeasurement> || std::is_same_v<T, TurbineTrim> ||
      std::is_same_v<T, FarmReference> || std::is_same_v<T, TurbineCommand> ||
      std::is_same_v<T, TurbineStatus>;
  void warn_foreign_turbine(Topic topic, std::uint16_t turbine_id) const;
  template <class T>
  void publish_ref(const T& sample, bool send_now = true) {
    std::size_t slot = 0;
    if constexpr (kRoutable<T>) {
      if (per_turbine(topic_of<T>)) slot = turbine_slot(topic_of<T>, sample.turbine_id);
    }
    ensure_writer(topic_of<T>);
    if (defers_on_this_thread()) {
      // A receive thread acting a step: it must not wait (see kWriteBlocking). Once one sample
      // is handed to the caller, the rest of the act follows it, in order.
      if (deferred_.empty() && write(SampleRef{&sample}, slot, send_now)) return;
      deferred_.push_back({OwnedSample{sample}, slot, send_now});
      return;
    }
    write_waiting(SampleRef{&sample}, slot, topic_of<T>, send_now);
  }
  template <class T>
  void publish_refs(const std::vector<T>& samples) {
    // A writer's samples are sent at its last one before another writer's (or the end).
    for (std::size_t i = 0; i < samples.size(); ++i) {
      bool last_of_writer = i + 1 == samples.size();
      if constexpr (kRoutable<T>) {
        last_of_writer = last_of_writer || (per_turbine(topic_of<T>) &&
                                            samples[i + 1].turbine_id != samples[i].turbine_id);
      }
      publish_ref(samples[i], last_of_writer);
    }
  }
  // Writes, retrying while the writer's history is full, up to kMaxBlocking.
  void write_waiting(SampleRef sample, std::size_t slot, Topic topic, bool send_now);
  // True on the thread that runs this bus's act() (Bus::act_when_ready).
  bool defers_on_this_thread() const;
  // Publishes, on the caller's thread, what an act() could not (deferred_).
  void flush_deferred();
  void ensure_writer(Topic topic);
  // The index of `turbine_id` in options().turbines; throws std::invalid_argument if absent.
  std::size_t turbine_slot(Topic topic, std::uint16_t turbine_id) const;

  template <class T>
  std::size_t take_queue(std::vector<T>& out) {
    if (!has_reader(topic_of<T>)) throw_not_subscribed(topic_of<T>);
    std::lock_guard lock(mutex_);
    auto& q = std::get<Queue<T>>(queues_);
    const std::size_t n = q.size();
    out.reserve(out.size() + n);
    for (auto& s : q) out.push_back(std::move(s.sample));
    q.clear();
    pending_ -= n;
    return n;
  }
  template <class T>
  std::size_t take_queue(std::vector<Received<T>>& out) {
    if (!has_reader(topic_of<T>)) throw_not_subscribed(topic_of<T>);
    std::lock_guard lock(mutex_);
    auto& q = std::get<Queue<T>>(queues_);
    const std::size_t n = q.size();
    out.reserve(out.size() + n);
    for (auto& s : q) out.push_back(std::move(s));
    q.clear();
    pending_ -= n;
    return n;
  }
  [[noreturn]] static void throw_not_subscribed(Topic topic);
  // After a delivery: wakes wait(), or runs the wait_ready() caller's drain and ready and wakes
  // it if they say so (see Bus::wait_ready).
  void wake_waiter();
  WaitResult wait_result(bool woke);  // under mutex_: consumes an interrupt

  const BusOptions options_;
  std::unordered_map<std::uint16_t, std::size_t> turbine_slots_;  // options_.turbines inverted

  std::mutex endpoint_mutex_;  // serialises create_reader/create_writer
  std::array<std::atomic<bool>, kTopicCount> reader_{};
  std::array<std::atomic<bool>, kTopicCount> writer_{};

  // The wait_ready() caller's functions while it blocks (null otherwise). The receive path holds
  // waiter_mutex_ while it runs them, so the caller, which takes it to leave, never runs them at
  // the same time. Lock order: waiter_mutex_, then mutex_ (drain() takes from the queues).
  struct Waiter {
    const std::function<void()>* drain = nullptr;
    const std::function<bool()>* ready = nullptr;
    const std::function<bool()>* act = nullptr;  // act_when_ready()
  };
  WaitResult wait_for_waiter(std::chrono::nanoseconds timeout, Waiter waiter);
  std::mutex waiter_mutex_;
  Waiter waiter_;                    // guarded by waiter_mutex_
  std::exception_ptr waiter_error_;  // what its drain() or ready() threw; guarded by waiter_mutex_
  bool waiter_woken_ = false;        // guarded by mutex_
  std::chrono::steady_clock::time_point last_act_{};  // guarded by mutex_
  // What an act() on the receive path could not write (its writer's history was full), for the
  // caller to publish before it goes on; guarded by waiter_mutex_ (the act holds it).
  using OwnedSample = Messages::Apply<std::variant>;
  struct Deferred {
    OwnedSample sample;
    std::size_t slot = 0;
    bool send_now = true;
  };
  std::vector<Deferred> deferred_;

  std::mutex mutex_;  // guards the queues, pending_, interrupted_, waiter_woken_
  std::condition_variable cv_;
  Messages::ApplyEach<std::tuple, Queue> queues_;  // one per topic
  std::size_t pending_ = 0;
  bool interrupted_ = false;
};

}  // namespace farm::transport::detail
