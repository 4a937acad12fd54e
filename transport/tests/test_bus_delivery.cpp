// Two buses, one publishing and one subscribing, for every vendor pair: in-process, Fast->Fast,
// Cyclone->Cyclone, Fast->Cyclone and Cyclone->Fast (both vendors in this one process, over UDP
// on the loopback for the mixed pairs). Every type with every field arrives bit for bit, in
// publish order; run control reaches a late subscriber and per-step data does not; a bus on
// another domain receives nothing.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "transport/bus.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using namespace std::chrono_literals;

// Both endpoints of every topic matched, in both directions of discovery: the writer knows the
// reader and the reader knows the writer. (A test-only readiness check: the services use the
// Announce handshake.)
bool connected(const Bus& publisher, const Bus& subscriber, const std::vector<Topic>& topics) {
  for (Topic t : topics) {
    if (publisher.matched_readers(t) < 1 || subscriber.matched_writers(t) < 1) return false;
  }
  return true;
}

const std::vector<Topic> kEveryTopic(kAllTopics.begin(), kAllTopics.end());

class TransportDelivery : public ::testing::TestWithParam<Pair> {
 protected:
  std::unique_ptr<Bus> make(Vendor vendor, const std::string& name, int domain_id = -1) {
    return make_bus(options(vendor, domain_id < 0 ? lease_.id() : domain_id, name));
  }
  DomainLease lease_ = lease_domain();
};

TEST_P(TransportDelivery, EveryTypeWithEveryFieldArrivesBitIdentical) {
  auto pub = make(GetParam().publisher, "pub");
  auto sub = make(GetParam().subscriber, "sub");
  Received r = subscribe(*sub, kEveryTopic);
  for (Topic t : kEveryTopic) pub->advertise(t);
  ASSERT_TRUE(eventually([&] { return connected(*pub, *sub, kEveryTopic); }))
      << "discovery did not match every topic";

  // Two samples per type: ordinary values, then the awkward doubles (signed zero, subnormal,
  // extremes, infinities, a NaN with a payload) and the longest and empty strings. Run control
  // keeps one sample per instance and writer, so the two samples are distinct instances. The
  // types with few doubles (TurbineTrim, FarmStatus) get enough awkward samples between them to
  // carry every awkward value in every field position; ParticipantReport has three instances,
  // one with a role this program does not know. PlantRecord: a full block of ordinary values,
  // two of awkward ones (between them every awkward value in every field of every entry type),
  // and two short blocks (a farm's last) whose unused entries must arrive as zeros. StatusRecord
  // likewise: a full block, one of awkward values, and two short ones.
  const std::vector<TurbineMeasurement> measurements = {measurement(1), measurement(2, true)};
  const std::vector<TurbineCommand> commands = {command(3), command(4, true)};
  const std::vector<TurbineStatus> statuses = {status(5), status(6, true)};
  const std::vector<FarmReference> references = {reference(7), reference(8, true)};
  const std::vector<PlantTruth> truths = {truth(9), truth(10, true)};
  const std::vector<Announce> announces = {announce(11), announce(12)};
  const std::vector<Start> starts = {start(13)};
  const std::vector<Stop> stops = {stop(15)};
  const std::vector<TurbineTrim> trims = {trim(31), trim(32, true), trim(34, true), trim(36, true),
                                          trim(38, true)};
  const std::vector<FarmStatus> farm_statuses = {farm_status(41), farm_status(40, true),
                                                 farm_status(43, true), farm_status(46, true)};
  const std::vector<ParticipantReport> reports = {report(16), report(17), report(18)};
  const std::vector<PlantRecord> plant_records = {
      plant_record(51), plant_record(52, true), plant_record(53, true), plant_record(54, false, 1),
      plant_record(55, true, 5)};
  const std::vector<StatusRecord> status_records = {status_record(61), status_record(62, true),
                                                    status_record(63, false, 1),
                                                    status_record(64, true, 4)};
  for (std::size_t i = 0; i < 2; ++i) {
    pub->publish(measurements[i]);
    pub->publish(commands[i]);
    pub->publish(statuses[i]);
    pub->publish(references[i]);
    pub->publish(truths[i]);
    pub->publish(announces[i]);
  }
  for (const auto& s : trims) pub->publish(s);
  for (const auto& s : farm_statuses) pub->publish(s);
  for (const auto& s : reports) pub->publish(s);
  for (const auto& s : plant_records) pub->publish(s);
  for (const auto& s : status_records) pub->publish(s);
  pub->publish(starts[0]);
  pub->publish(stops[0]);

  const std::size_t expected = measurements.size() + commands.size() + statuses.size() +
                               references.size() + truths.size() + announces.size() +
                               starts.size() + stops.size() + trims.size() + farm_statuses.size() +
                               reports.size() + plant_records.size() + status_records.size();
  ASSERT_TRUE(receive_until(*sub, r, [&] { return r.total() >= expected; }))
      << "received " << r.total() << " of " << expected;
  expect_same_sequence(r.measurements, measurements);
  expect_same_sequence(r.commands, commands);
  expect_same_sequence(r.statuses, statuses);
  expect_same_sequence(r.references, references);
  expect_same_sequence(r.truths, truths);
  expect_same_sequence(r.announces, announces);
  expect_same_sequence(r.starts, starts);
  expect_same_sequence(r.stops, stops);
  expect_same_sequence(r.trims, trims);
  expect_same_sequence(r.farm_statuses, farm_statuses);
  expect_same_sequence(r.reports, reports);
  expect_same_sequence(r.plant_records, plant_records);
  ASSERT_EQ(r.plant_records.size(), 5u);
  EXPECT_EQ(r.plant_records[3].count, 1);
  EXPECT_EQ(r.plant_records[4].count, 5);
  for (const auto& p : r.plant_records) expect_unused_entries_zero(p);
  expect_same_sequence(r.status_records, status_records);
  ASSERT_EQ(r.status_records.size(), 4u);
  EXPECT_EQ(r.status_records[2].count, 1);
  EXPECT_EQ(r.status_records[3].count, 4);
  for (const auto& p : r.status_records) expect_unused_entries_zero(p);
}

TEST_P(TransportDelivery, SamplesArriveInPublishOrderAcrossInstances) {
  // 24 turbines (more instances than Fast DDS's default limit of 10) x 12 steps, interleaved
  // over five topics: take() must give each topic's samples in publish order, although both
  // middlewares hand samples out grouped by instance. FarmStatus is keyless (one instance):
  // its samples, several per step, arrive in publish order too. PlantRecord's 4 blocks (its
  // instances) and StatusRecord's 3 go out in another order every step.
  auto pub = make(GetParam().publisher, "pub");
  auto sub = make(GetParam().subscriber, "sub");
  const std::vector<Topic> topics = {Topic::kTurbineStatus, Topic::kTurbineMeasurement,
                                     Topic::kTurbineTrim,   Topic::kFarmStatus,
                                     Topic::kPlantRecord,   Topic::kStatusRecord};
  Received r = subscribe(*sub, topics);
  for (Topic t : topics) pub->advertise(t);
  ASSERT_TRUE(eventually([&] { return connected(*pub, *sub, topics); }));

  std::vector<TurbineStatus> statuses;
  std::vector<TurbineMeasurement> measurements;
  std::vector<TurbineTrim> trims;
  std::vector<FarmStatus> farm_statuses;
  std::vector<PlantRecord> plant_records;
  std::vector<StatusRecord> status_records;
  for (int step = 1; step <= 12; ++step) {
    for (int k = 0; k < 24; ++k) {
      const std::uint16_t id = static_cast<std::uint16_t>(k % 2 == 0 ? 24 - k : k);  // not sorted
      TurbineStatus s = status(step * 100 + k);
      s.turbine_id = id;
      s.step = step;
      statuses.push_back(s);
      pub->publish(s);
      if (k % 3 == 0) {
        TurbineMeasurement m = measurement(step * 100 + k);
        m.turbine_id = id;
        m.step = step;
        measurements.push_back(m);
        pub->publish(m);
      }
      if (k % 4 == 1) {
        TurbineTrim t = trim(step * 100 + k);
        t.turbine_id = id;
        t.step = step;
        trims.push_back(t);
        pub->publish(t);
      }
      if (k % 8 == 0) {
        FarmStatus f = farm_status(step * 100 + k);
        f.step = step * 100 + k;
        farm_statuses.push_back(f);
        pub->publish(f);
      }
      if (k % 6 == 5) {
        PlantRecord p = plant_record(step * 100 + k);
        p.block = static_cast<std::uint16_t>((k / 6 + step) % 4);
        p.step = step;
        plant_records.push_back(p);
        pub->publish(p);
      }
      if (k % 8 == 3) {
        StatusRecord b = status_record(step * 100 + k);
        b.block = static_cast<std::uint16_t>((k / 8 + step) % 3);
        b.step = step;
        status_records.push_back(b);
        pub->publish(b);
      }
    }
  }
  ASSERT_TRUE(receive_until(*sub, r,
                            [&] {
                              return r.statuses.size() >= statuses.size() &&
                                     r.measurements.size() >= measurements.size() &&
                                     r.trims.size() >= trims.size() &&
                                     r.farm_statuses.size() >= farm_statuses.size() &&
                                     r.plant_records.size() >= plant_records.size() &&
                                     r.status_records.size() >= status_records.size();
                            }))
      << "received " << r.statuses.size() << " statuses, " << r.measurements.size()
      << " measurements, " << r.trims.size() << " trims, " << r.farm_statuses.size()
      << " farm statuses, " << r.plant_records.size() << " plant records, "
      << r.status_records.size() << " status records";
  expect_same_sequence(r.statuses, statuses);
  expect_same_sequence(r.measurements, measurements);
  expect_same_sequence(r.trims, trims);
  expect_same_sequence(r.farm_statuses, farm_statuses);
  expect_same_sequence(r.plant_records, plant_records);
  expect_same_sequence(r.status_records, status_records);
}

TEST_P(TransportDelivery, RunControlReachesALateSubscriberAndPerStepDataDoesNot) {
  auto pub = make(GetParam().publisher, "pub");
  for (Topic t : kEveryTopic) pub->advertise(t);
  // Before anyone subscribes: three Announce instances (one updated: only its latest counts),
  // a Start, two Stops (one instance: the latest counts), three ParticipantReport instances
  // (keyed by role and turbine id: the plant's and the observer's share turbine id 0; the
  // plant's updated), and per-step data (volatile: gone).
  Announce plant = announce(21);
  plant.role = Role::kPlant;
  plant.turbine_id = 0;
  plant.state = ParticipantState::kJoining;
  Announce agent1 = announce(22);
  agent1.role = Role::kAgent;
  agent1.turbine_id = 1;
  Announce agent2 = agent1;
  agent2.turbine_id = 2;
  pub->publish(plant);
  pub->publish(agent1);
  pub->publish(agent2);
  plant.state = ParticipantState::kReady;
  pub->publish(plant);
  pub->publish(start(23));
  pub->publish(stop(24));
  pub->publish(stop(25));
  ParticipantReport plant_report = report(30);
  plant_report.role = Role::kPlant;
  plant_report.turbine_id = 0;
  ParticipantReport agent_report = report(31);
  agent_report.role = Role::kAgent;
  agent_report.turbine_id = 1;
  ParticipantReport observer_report = report(32);
  observer_report.role = Role::kObserver;
  observer_report.turbine_id = 0;
  pub->publish(plant_report);
  pub->publish(agent_report);
  pub->publish(observer_report);
  plant_report.step += 1;
  plant_report.solver_internal_steps += 1;
  pub->publish(plant_report);
  pub->publish(status(26));
  pub->publish(command(27));
  pub->publish(trim(33));
  pub->publish(farm_status(34));
  pub->publish(plant_record(35));
  pub->publish(status_record(36));

  auto sub = make(GetParam().subscriber, "late");
  Received r = subscribe(*sub, kEveryTopic);
  ASSERT_TRUE(receive_until(*sub, r,
                            [&] {
                              return r.announces.size() >= 3 && r.starts.size() >= 1 &&
                                     r.stops.size() >= 1 && r.reports.size() >= 3;
                            }))
      << "late subscriber got " << r.announces.size() << " announces, " << r.starts.size()
      << " starts, " << r.stops.size() << " stops, " << r.reports.size() << " reports";

  // Per-step data published from now on arrives; what was published before did not.
  ASSERT_TRUE(eventually([&] { return connected(*pub, *sub, {Topic::kTurbineStatus}); }));
  pub->publish(status(28));
  ASSERT_TRUE(receive_until(*sub, r, [&] { return !r.statuses.empty(); }));
  r.take_from(*sub);
  expect_same_sequence(r.statuses, {status(28)});
  EXPECT_TRUE(r.commands.empty());
  EXPECT_TRUE(r.trims.empty());
  EXPECT_TRUE(r.farm_statuses.empty());
  EXPECT_TRUE(r.plant_records.empty());
  EXPECT_TRUE(r.status_records.empty());
  // In the writer's publish order of the samples kept: agent1, agent2, then plant's update.
  expect_same_sequence(r.announces, {agent1, agent2, plant});
  expect_same_sequence(r.starts, {start(23)});
  expect_same_sequence(r.stops, {stop(25)});
  expect_same_sequence(r.reports, {agent_report, observer_report, plant_report});
}

TEST_P(TransportDelivery, ABusOnAnotherDomainReceivesNothing) {
  DomainLease other_domain = lease_domain();
  ASSERT_NE(other_domain.id(), lease_.id());
  auto pub = make(GetParam().publisher, "pub");
  auto sub = make(GetParam().subscriber, "same-domain");
  auto stranger = make(GetParam().subscriber, "other-domain", other_domain.id());
  Received r = subscribe(*sub, kEveryTopic);
  Received s = subscribe(*stranger, kEveryTopic);
  for (Topic t : kEveryTopic) pub->advertise(t);
  ASSERT_TRUE(eventually([&] { return connected(*pub, *sub, kEveryTopic); }));

  for (int i = 0; i < 5; ++i) {
    pub->publish(measurement(i));
    pub->publish(status(i));
    pub->publish(announce(i));
    pub->publish(farm_status(i));
    pub->publish(report(i));
    pub->publish(plant_record(i));
    pub->publish(status_record(i));
  }
  pub->publish(start(9));
  pub->publish(stop(9));
  ASSERT_TRUE(receive_until(*sub, r, [&] { return r.total() >= 37; }));

  // The stranger's domain has no writer at all; by now the data has reached the same-domain
  // subscriber, so anything leaking across domains would have had its chance.
  EXPECT_EQ(stranger->wait(100ms), WaitResult::kTimeout);
  s.take_from(*stranger);
  EXPECT_EQ(s.total(), 0u);
  for (Topic t : kEveryTopic) EXPECT_EQ(stranger->matched_writers(t), 0u) << topic_name(t);
  EXPECT_EQ(pub->matched_readers(Topic::kTurbineStatus), 1u) << "only the same-domain reader";
}

// Bus::wait_acknowledged: over DDS, false while a matched reader cannot acknowledge (its
// process is stopped), true once it has; in-process, true at once. The DDS reader lives in a
// child process, forked before this one starts any middleware thread: CTest runs every test in a
// process of its own (run the binary with --gtest_filter for this test alone).
TEST_P(TransportDelivery, WaitAcknowledgedWaitsForEveryMatchedReader) {
  if (GetParam().publisher == Vendor::kInProcess) {
    // In-process delivery is over when publish() returns: acknowledged at once, sample there.
    auto pub = make(Vendor::kInProcess, "pub");
    auto sub = make(Vendor::kInProcess, "sub");
    sub->subscribe(Topic::kStop);
    pub->publish(stop(41));
    EXPECT_TRUE(pub->wait_acknowledged(Topic::kStop, 0ms));
    expect_same_sequence(sub->take<Stop>(), {stop(41)});
    return;
  }
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // gone with the test, whatever happens to it
    if (::getppid() != parent) ::_exit(1);
    ::close(ready[0]);
    try {
      auto sub = make(GetParam().subscriber, "child");
      sub->subscribe(Topic::kStop);
      const char byte = 1;
      if (::write(ready[1], &byte, 1) != 1) ::_exit(2);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(3);  // never back into the test framework: the parent sees the pipe close
    }
  }
  // Killed and reaped however the test ends.
  struct Reaper {
    pid_t pid;
    ~Reaper() {
      ::kill(pid, SIGKILL);
      int status = 0;
      ::waitpid(pid, &status, 0);
    }
  } reaper{child};
  ::close(ready[1]);
  pollfd ready_fd{ready[0], POLLIN, 0};
  ASSERT_EQ(::poll(&ready_fd, 1, static_cast<int>(kGenerous.count() * 1000)), 1);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1) << "the child could not make its bus";
  ::close(ready[0]);
  auto pub = make(GetParam().publisher, "pub");
  pub->advertise(Topic::kStop);
  EXPECT_TRUE(eventually([&] { return pub->matched_readers(Topic::kStop) >= 1; }));
  EXPECT_TRUE(pub->wait_acknowledged(Topic::kStop, 0ms)) << "nothing published yet";

  ::kill(child, SIGSTOP);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, WUNTRACED), child);
  ASSERT_TRUE(WIFSTOPPED(status));
  pub->publish(stop(40));
  EXPECT_FALSE(pub->wait_acknowledged(Topic::kStop, 300ms)) << "a stopped reader acknowledged";
  ::kill(child, SIGCONT);
  EXPECT_TRUE(pub->wait_acknowledged(Topic::kStop, kGenerous));
}

// Bus::wait_ready: the receive path runs drain and ready as samples arrive and wakes the caller
// once the set is complete, with every sample; what drain throws there reaches the caller.
TEST_P(TransportDelivery, WaitReadyWakesOnceTheInputSetIsComplete) {
  auto pub = make(GetParam().publisher, "pub");
  auto sub = make(GetParam().subscriber, "sub");
  sub->subscribe(Topic::kTurbineCommand);
  pub->advertise(Topic::kTurbineCommand);
  ASSERT_TRUE(eventually([&] { return connected(*pub, *sub, {Topic::kTurbineCommand}); }));
  std::vector<TurbineCommand> got;
  std::atomic<int> drains{0};
  const std::function<void()> drain = [&] {
    ++drains;
    sub->take_into(got);
  };
  const std::function<bool()> ready = [&] { return got.size() >= 3; };
  std::vector<TurbineCommand> sent = {command(1), command(2), command(3)};
  std::atomic<bool> woke{false};
  WaitResult result = WaitResult::kTimeout;
  std::thread waiter([&] {
    result = sub->wait_ready(10s, drain, ready);
    woke = true;
  });
  for (const auto& c : sent) {
    std::this_thread::sleep_for(20ms);
    EXPECT_FALSE(woke.load()) << "woke before the set was complete";
    pub->publish(c);
  }
  waiter.join();
  EXPECT_EQ(result, WaitResult::kData);
  expect_same_sequence(got, sent);
  EXPECT_GE(drains.load(), 3);  // on the receive path, once per delivery (or batch)

  const std::function<void()> failing = [] { throw std::runtime_error("drain failed"); };
  std::atomic<bool> threw{false};
  std::atomic<bool> done{false};
  std::thread thrower([&] {
    // A sample may already be queued when it starts waiting (then it returns at once, kData).
    for (int i = 0; i < 200 && !threw; ++i) {
      try {
        sub->wait_ready(1s, failing, ready);
        sub->take<TurbineCommand>();
      } catch (const std::runtime_error&) {
        threw = true;
      }
    }
    done = true;
  });
  for (int i = 0; i < 200 && !done; ++i) {
    pub->publish(command(4));
    std::this_thread::sleep_for(20ms);
  }
  thrower.join();
  EXPECT_TRUE(threw.load());
}

// Bus::act_when_ready: a lock-step ping-pong in which every step of the subscriber (take the
// command of step k, answer with its status) runs where the command arrives: on a DDS bus the
// receive thread, which may publish from there; in-process the caller itself. What an act
// throws reaches the caller; without inputs the call times out.
TEST_P(TransportDelivery, ActWhenReadyRunsEachStepWhereItsInputsArrive) {
  auto pub = make(GetParam().publisher, "pub");
  auto sub = make(GetParam().subscriber, "sub");
  sub->subscribe(Topic::kTurbineCommand);
  sub->advertise(Topic::kTurbineStatus);
  Received r = subscribe(*pub, {Topic::kTurbineStatus});
  pub->advertise(Topic::kTurbineCommand);
  ASSERT_TRUE(eventually([&] {
    return connected(*pub, *sub, {Topic::kTurbineCommand}) &&
           connected(*sub, *pub, {Topic::kTurbineStatus});
  }));
  constexpr long kSteps = 6;
  long k = 0;
  std::vector<TurbineCommand> got;
  std::vector<std::thread::id> act_threads;
  const std::function<void()> drain = [&] { sub->take_into(got); };
  const std::function<bool()> ready = [&] { return static_cast<long>(got.size()) > k; };
  const std::function<bool()> act = [&] {
    act_threads.push_back(std::this_thread::get_id());
    TurbineStatus answer = status(static_cast<int>(k));
    answer.step = got[static_cast<std::size_t>(k)].step;
    sub->publish(answer);
    return ++k < kSteps;
  };
  std::thread::id caller;
  std::thread stepper([&] {
    caller = std::this_thread::get_id();
    for (int waits = 0; k < kSteps && waits < 100; ++waits) {
      drain();
      while (k < kSteps && ready())
        if (!act()) break;
      if (k >= kSteps) break;
      ASSERT_NE(sub->act_when_ready(10s, drain, ready, act), WaitResult::kTimeout);
    }
  });
  const auto& answers = r.statuses;
  for (long j = 0; j < kSteps; ++j) {
    TurbineCommand c = command(static_cast<int>(j));
    c.step = 100 + j;
    pub->publish(c);
    const bool answered =
        receive_until(*pub, r, [&] { return answers.size() > static_cast<std::size_t>(j); });
    EXPECT_TRUE(answered) << "no answer to step " << j;
    if (!answered) break;
  }
  stepper.join();
  ASSERT_EQ(k, kSteps);
  ASSERT_EQ(answers.size(), static_cast<std::size_t>(kSteps));
  for (long j = 0; j < kSteps; ++j) EXPECT_EQ(answers[static_cast<std::size_t>(j)].step, 100 + j);
  const auto on_caller = std::count(act_threads.begin(), act_threads.end(), caller);
  // In-process the caller acts. Over DDS the receive path acts when the caller is waiting, which
  // a loaded machine does not guarantee at every step (the throw below shows it does act there).
  if (GetParam().subscriber == Vendor::kInProcess) {
    EXPECT_EQ(on_caller, kSteps) << "in-process, the caller acts";
  }

  // What an act throws on the receive path is rethrown in the caller (in-process the caller acts
  // itself: nothing to carry over).
  if (GetParam().subscriber != Vendor::kInProcess) {
    std::thread::id failed_on;
    const std::function<bool()> failing = [&]() -> bool {
      failed_on = std::this_thread::get_id();
      throw std::runtime_error("act failed");
    };
    const std::function<bool()> always = [] { return true; };
    std::atomic<bool> rethrown{false};
    std::thread thrower([&] {
      for (int i = 0; i < 200 && !rethrown; ++i) {
        sub->take<TurbineCommand>();
        try {
          sub->act_when_ready(
              1s, [] {}, always, failing);
        } catch (const std::runtime_error&) {
          rethrown = failed_on != std::this_thread::get_id();
        }
      }
    });
    for (int i = 0; i < 200 && !rethrown; ++i) {
      pub->publish(command(7));
      std::this_thread::sleep_for(20ms);
    }
    thrower.join();
    EXPECT_TRUE(rethrown.load());
  }
  // Without inputs it times out (a command still in flight from above returns it at once, once).
  const std::function<void()> discard = [&] { sub->take<TurbineCommand>(); };
  const std::function<bool()> never = [] { return false; };
  WaitResult quiet = WaitResult::kData;
  for (int i = 0; i < 5 && quiet != WaitResult::kTimeout; ++i) {
    discard();
    quiet = sub->act_when_ready(50ms, discard, never, act);
  }
  EXPECT_EQ(quiet, WaitResult::kTimeout);
}

INSTANTIATE_TEST_SUITE_P(Pairs, TransportDelivery, ::testing::ValuesIn(kVendorPairs),
                         [](const auto& info) { return pair_name(info.param); });

}  // namespace
}  // namespace farm::transport::testing
