#include "transport/detail/queued_bus.h"

#include "transport/detail/qos.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace farm::transport::detail {

std::int64_t monotonic_source_time_ns(std::int64_t& last) {
  constexpr std::int64_t kMinStepNs = 1000;
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  last = std::max(now, last + kMinStepNs);
  return last;
}

void validate_string(const std::string& value, std::size_t max_bytes, std::string_view structure,
                     std::string_view field) {
  const auto name = [&] { return std::string(structure) + "." + std::string(field); };
  if (value.size() > max_bytes) {
    throw std::invalid_argument(name() + ": " + std::to_string(value.size()) +
                                " bytes, the wire allows at most " + std::to_string(max_bytes) +
                                " (string<" + std::to_string(max_bytes) + "> in farm.idl)");
  }
  if (value.find('\0') != std::string::npos) {
    throw std::invalid_argument(name() + ": contains a NUL byte");
  }
}

namespace {
// The bus whose act() this thread is running, if any. A delivery made from there (the act's own
// publish reaching a reader in this process: its own bus, or another bus whose middleware
// delivers locally on the writer's thread) must not run a waiter: it would run one step inside
// another, or wait for the waiter mutex this thread holds. It wakes that bus's caller instead,
// which then drains and acts on its own thread.
thread_local const QueuedBus* acting_bus = nullptr;
}  // namespace

bool QueuedBus::defers_on_this_thread() const {
  return acting_bus == this;
}

void QueuedBus::write_waiting(SampleRef sample, std::size_t slot, Topic topic, bool send_now) {
  if (write(sample, slot, send_now)) return;
  const auto deadline = std::chrono::steady_clock::now() + kMaxBlocking;
  while (!write(sample, slot, send_now)) {
    if (std::chrono::steady_clock::now() >= deadline) {
      throw std::runtime_error("publish on " + std::string(topic_name(topic)) + ": the writer's " +
                               "history stayed full for " + std::to_string(kMaxBlocking.count()) +
                               " s (a reader stopped acknowledging)");
    }
    std::this_thread::sleep_for(kWriteRetryPeriod);
  }
}

void QueuedBus::flush_deferred() {
  std::vector<Deferred> todo;
  {
    std::lock_guard waiter_lock(waiter_mutex_);
    todo.swap(deferred_);
  }
  for (const auto& d : todo) {
    std::visit(
        [&](const auto& s) {
          using T = std::remove_cvref_t<decltype(s)>;
          write_waiting(SampleRef{&s}, d.slot, topic_of<T>, d.send_now);
        },
        d.sample);
  }
}

QueuedBus::QueuedBus(BusOptions options) : options_(std::move(options)) {
  for (std::size_t i = 0; i < options_.turbines.size(); ++i)
    turbine_slots_.emplace(options_.turbines[i], i);
}

std::size_t QueuedBus::turbine_slot(Topic topic, std::uint16_t turbine_id) const {
  if (auto it = turbine_slots_.find(turbine_id); it != turbine_slots_.end()) return it->second;
  throw std::invalid_argument(std::string(topic_name(topic)) + " for turbine " +
                              std::to_string(turbine_id) +
                              ": not one of this bus's turbines (BusOptions::turbines)");
}

void QueuedBus::subscribe(Topic topic) {
  if (has_reader(topic)) return;
  std::lock_guard lock(endpoint_mutex_);
  if (has_reader(topic)) return;
  create_reader(topic);
  reader_[topic_index(topic)].store(true);
}

void QueuedBus::advertise(Topic topic) {
  ensure_writer(topic);
}

void QueuedBus::ensure_writer(Topic topic) {
  if (has_writer(topic)) return;
  std::lock_guard lock(endpoint_mutex_);
  if (has_writer(topic)) return;
  create_writer(topic);
  writer_[topic_index(topic)].store(true);
}

WaitResult QueuedBus::wait(std::chrono::nanoseconds timeout) {
  using Clock = std::chrono::steady_clock;
  // Longer than any run; keeps now + timeout clear of overflow in the library's clock conversion.
  constexpr std::chrono::nanoseconds kForever = std::chrono::hours(24 * 365);
  const auto bounded = std::clamp(timeout, std::chrono::nanoseconds::zero(), kForever);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(bounded);
  std::unique_lock lock(mutex_);
  const bool woke = cv_.wait_until(lock, deadline, [this] { return interrupted_ || pending_ > 0; });
  return wait_result(woke);
}

WaitResult QueuedBus::wait_result(bool woke) {
  if (interrupted_) {
    interrupted_ = false;
    return WaitResult::kInterrupted;
  }
  return woke ? WaitResult::kData : WaitResult::kTimeout;
}

WaitResult QueuedBus::wait_ready(std::chrono::nanoseconds timeout,
                                 const std::function<void()>& drain,
                                 const std::function<bool()>& ready) {
  return wait_for_waiter(timeout, {&drain, &ready, nullptr});
}

WaitResult QueuedBus::act_when_ready(std::chrono::nanoseconds timeout,
                                     const std::function<void()>& drain,
                                     const std::function<bool()>& ready,
                                     const std::function<bool()>& act) {
  return wait_for_waiter(timeout, {&drain, &ready, receives_on_own_thread() ? &act : nullptr});
}

WaitResult QueuedBus::wait_for_waiter(std::chrono::nanoseconds timeout, Waiter waiter) {
  using Clock = std::chrono::steady_clock;
  constexpr std::chrono::nanoseconds kForever = std::chrono::hours(24 * 365);
  const auto bounded = std::clamp(timeout, std::chrono::nanoseconds::zero(), kForever);
  const auto span = std::chrono::duration_cast<Clock::duration>(bounded);
  auto deadline = Clock::now() + span;
  {
    std::lock_guard waiter_lock(waiter_mutex_);
    std::lock_guard lock(mutex_);
    // Arrived since the caller drained: it drains them itself.
    if (interrupted_ || pending_ > 0) return wait_result(true);
    waiter_ = waiter;
    waiter_woken_ = false;
    last_act_ = {};
  }
  bool woke = false;
  {
    std::unique_lock lock(mutex_);
    for (;;) {
      woke = cv_.wait_until(lock, deadline, [this] { return interrupted_ || waiter_woken_; });
      // The timeout counts from the last act() on the receive path.
      if (woke || last_act_ + span <= deadline) break;
      deadline = last_act_ + span;
    }
  }
  // Waits for a drain() or act() in progress on the receive path to end: from here on only the
  // caller runs its functions.
  std::exception_ptr error;
  WaitResult result = WaitResult::kTimeout;
  {
    std::lock_guard waiter_lock(waiter_mutex_);
    waiter_ = {};
    error = std::exchange(waiter_error_, nullptr);
    std::lock_guard lock(mutex_);
    result = wait_result(woke || waiter_woken_);
  }
  if (error) std::rethrow_exception(error);
  flush_deferred();
  return result;
}

void QueuedBus::wake_waiter() {
  if (acting_bus != nullptr) {
    {
      std::lock_guard lock(mutex_);
      waiter_woken_ = true;
    }
    cv_.notify_all();
    return;
  }
  std::unique_lock waiter_lock(waiter_mutex_);
  if (waiter_.drain == nullptr) {
    waiter_lock.unlock();
    cv_.notify_all();  // wait(), or nobody
    return;
  }
  bool wake = true;
  try {
    (*waiter_.drain)();
    wake = (*waiter_.ready)();
    if (wake && waiter_.act) {
      acting_bus = this;
      struct Reset {
        ~Reset() { acting_bus = nullptr; }
      } reset;
      bool more = true;
      do {
        more = (*waiter_.act)();
        {
          std::lock_guard lock(mutex_);
          last_act_ = std::chrono::steady_clock::now();
        }
        // A sample it could not write: the caller publishes it (waiting) before the next step.
        if (!deferred_.empty()) break;
        if (more) (*waiter_.drain)();
      } while (more && (*waiter_.ready)());
      wake = !more || !deferred_.empty();
    }
  } catch (...) {
    // The caller gets it from the wait: what drain() took before it threw is not taken again.
    waiter_error_ = std::current_exception();
    waiter_ = {};  // not run again for this wait
    wake = true;
  }
  {
    std::lock_guard lock(mutex_);
    wake = wake || pending_ > 0 || interrupted_;
    if (!wake) return;
    waiter_woken_ = true;
  }
  waiter_lock.unlock();
  cv_.notify_all();
}

void QueuedBus::interrupt() {
  {
    std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

void QueuedBus::warn_foreign_turbine(Topic topic, std::uint16_t turbine_id) const {
  spdlog::warn("{}: dropped {} samples for another turbine than {}, written in its partition",
               options_.participant_name, topic_name(topic), turbine_id);
}

void QueuedBus::throw_not_subscribed(Topic topic) {
  throw std::logic_error("take on " + std::string(topic_name(topic)) +
                         ": the bus did not subscribe to it");
}

}  // namespace farm::transport::detail
