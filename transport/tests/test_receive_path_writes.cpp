// A step acted on the receive path (Bus::act_when_ready) never waits for a full writer: the
// receive thread is the one that reads the acknowledgments that would free it. What it cannot
// write is published by the caller's thread, in publish order, before the caller goes on; the
// caller's own publishes wait and retry. Checked on a QueuedBus whose "middleware" is this
// test: a writer that reports a full history on demand, and a receive thread of the test's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "transport/detail/queued_bus.h"

namespace farm::transport {
namespace {

using namespace std::chrono_literals;

class FullOnDemandBus final : public detail::QueuedBus {
 public:
  explicit FullOnDemandBus(BusOptions options = {}) : QueuedBus(std::move(options)) {}
  std::size_t matched_readers(Topic) const override { return 1; }
  std::size_t matched_writers(Topic) const override { return 1; }
  bool wait_acknowledged(Topic, std::chrono::nanoseconds) override { return true; }
  ParticipantId local_participant() const override { return {1}; }
  bool participant_alive(const ParticipantId&) const override { return true; }

  // The next `n` writes find the history full.
  void fill(int n) { full_writes_ = n; }
  struct Written {
    std::int64_t step;
    std::thread::id thread;
    bool send_now = true;
    std::size_t slot = 0;
  };
  std::vector<Written> written() {
    std::lock_guard lock(mutex_);
    return written_;
  }
  // What the middleware's receive thread does with an arriving sample (here: the caller's).
  void arrive(const TurbineMeasurement& m) { deliver_one(m, WriterId{{1}}); }

 protected:
  void create_reader(Topic) override {}
  void create_writer(Topic) override {}
  bool receives_on_own_thread() const override { return true; }
  bool write(detail::SampleRef sample, std::size_t slot, bool send_now) override {
    if (full_writes_.fetch_sub(1) > 0) return false;
    std::lock_guard lock(mutex_);
    if (const auto* c = std::get_if<const TurbineCommand*>(&sample))
      written_.push_back({(*c)->step, std::this_thread::get_id(), send_now});
    if (const auto* r = std::get_if<const PlantRecord*>(&sample))
      written_.push_back({(*r)->block, std::this_thread::get_id(), send_now});
    if (const auto* f = std::get_if<const FarmReference*>(&sample))
      written_.push_back({(*f)->effective_step, std::this_thread::get_id(), send_now, slot});
    return true;
  }

 private:
  std::atomic<int> full_writes_{0};
  std::mutex mutex_;
  std::vector<Written> written_;
};

// One run of three steps; step 1's first write finds the history full. Returns whether step 1
// was acted on the receive thread (it may be acted by the caller instead, if its input arrived
// before the caller was waiting).
bool three_steps_with_a_full_history() {
  FullOnDemandBus bus;
  bus.subscribe(Topic::kTurbineMeasurement);
  bus.advertise(Topic::kTurbineCommand);
  long k = 0;
  std::vector<TurbineMeasurement> got;
  std::vector<std::thread::id> acted_on;
  const std::function<void()> drain = [&] { bus.take_into(got); };
  const std::function<bool()> ready = [&] { return static_cast<long>(got.size()) > k; };
  // Each step publishes three commands (steps 10 k, 10 k + 1, 10 k + 2).
  const std::function<bool()> act = [&] {
    acted_on.push_back(std::this_thread::get_id());
    for (int j = 0; j < 3; ++j) bus.publish(TurbineCommand{1, 10 * k + j, 0.0, 0.0});
    return ++k < 3;
  };
  std::thread::id caller;
  std::thread stepper([&] {
    caller = std::this_thread::get_id();
    for (int waits = 0; k < 3 && waits < 50; ++waits) {
      drain();
      while (k < 3 && ready())
        if (!act()) break;
      if (k >= 3) break;
      bus.act_when_ready(10s, drain, ready, act);
    }
  });
  std::thread::id receive_thread = std::this_thread::get_id();
  for (long step = 0; step < 3; ++step) {
    std::this_thread::sleep_for(20ms);  // lets the caller wait (else it acts itself: see above)
    if (step == 1) bus.fill(1);
    bus.arrive(TurbineMeasurement{1, step});
  }
  stepper.join();
  EXPECT_EQ(k, 3);
  const auto w = bus.written();
  EXPECT_EQ(w.size(), 9u);
  if (w.size() != 9u || acted_on.size() != 3u) return false;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto step = i / 3;
    EXPECT_EQ(w[i].step, 10 * static_cast<std::int64_t>(step) + static_cast<std::int64_t>(i % 3))
        << "publish order kept, entry " << i;
    // Written where acted, except step 1 acted on the receive thread: its first write found
    // the history full, so it and the two after it were handed to the caller.
    const bool deferred = step == 1 && acted_on[1] == receive_thread;
    EXPECT_EQ(w[i].thread, deferred ? caller : acted_on[step]) << "entry " << i;
  }
  return acted_on[1] == receive_thread;
}

TEST(ReceivePathWrites, WhatAnActCannotWriteTheCallerPublishesInOrder) {
  bool deferred_once = false;
  for (int attempt = 0; attempt < 20 && !deferred_once && !HasFailure(); ++attempt)
    deferred_once = three_steps_with_a_full_history();
  EXPECT_TRUE(deferred_once) << "step 1 was never acted on the receive thread";
}

TEST(ReceivePathWrites, ThePublishersOwnWriteRetriesUntilTheHistoryHasRoom) {
  FullOnDemandBus bus;
  bus.advertise(Topic::kTurbineCommand);
  bus.fill(5);  // five attempts find it full, the sixth goes through
  bus.publish(TurbineCommand{1, 42, 0.0, 0.0});
  const auto w = bus.written();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].step, 42);
  EXPECT_EQ(w[0].thread, std::this_thread::get_id());
}

// Bus::publish_all lets the adapter pack a batch: every sample but the last is written with
// send_now false, also when a write finds the history full and is retried.
TEST(ReceivePathWrites, PublishAllSendsAtItsLastSample) {
  FullOnDemandBus bus;
  bus.advertise(Topic::kPlantRecord);
  bus.fill(2);
  std::vector<PlantRecord> records(3);
  for (std::uint16_t b = 0; b < 3; ++b) records[b].block = b;
  bus.publish_all(records);
  bus.publish(PlantRecord{});
  const auto w = bus.written();
  ASSERT_EQ(w.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(w[i].step, static_cast<std::int64_t>(i)) << "publish order kept";
    EXPECT_EQ(w[i].send_now, i == 2) << "entry " << i;
  }
  EXPECT_TRUE(w[3].send_now) << "a single publish is sent at once";
}

// With per-turbine routing every turbine has a writer of its own: a batch is sent at the last
// sample of each turbine's run of samples (the farm controller's relayed references), and
// without routing, one writer has them all.
TEST(ReceivePathWrites, PublishAllSendsEachTurbinesWriterAtItsLastSample) {
  const std::vector<std::uint16_t> turbines = {1, 1, 2, 2, 2, 3};
  std::vector<FarmReference> refs;
  for (std::size_t i = 0; i < turbines.size(); ++i)
    refs.push_back({turbines[i], 0, static_cast<std::int64_t>(i + 1), 5e6, 1e6});
  BusOptions routed;
  routed.turbines = {1, 2, 3};
  FullOnDemandBus per_turbine(routed);
  per_turbine.advertise(Topic::kFarmReference);
  per_turbine.fill(1);  // the first write finds the history full and is retried
  per_turbine.publish_all(refs);
  const auto w = per_turbine.written();
  ASSERT_EQ(w.size(), refs.size());
  const std::vector<bool> sent = {false, true, false, false, true, true};
  const std::vector<std::size_t> slots = {0, 0, 1, 1, 1, 2};
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w[i].step, static_cast<std::int64_t>(i + 1)) << "publish order kept";
    EXPECT_EQ(w[i].send_now, sent[i]) << "entry " << i;
    EXPECT_EQ(w[i].slot, slots[i]) << "entry " << i;
  }

  FullOnDemandBus one_writer;
  one_writer.advertise(Topic::kFarmReference);
  one_writer.publish_all(refs);
  const auto w1 = one_writer.written();
  ASSERT_EQ(w1.size(), refs.size());
  for (std::size_t i = 0; i < w1.size(); ++i)
    EXPECT_EQ(w1[i].send_now, i + 1 == w1.size()) << "entry " << i;
}

}  // namespace
}  // namespace farm::transport
