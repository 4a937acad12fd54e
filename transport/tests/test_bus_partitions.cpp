// Per-turbine routing (BusOptions::turbines, DDS partitions) for every vendor pair: a "plant"
// bus writes every turbine's per-turbine samples; an "agent" bus that lists one turbine receives
// that turbine's only, a bus without turbines (the default partition) and a bus that lists
// every turbine receive them all; a bus without turbines reaches every reader; the other topics
// are not partitioned; the matched counts are per turbine; a sample for a turbine the bus does
// not list is refused before anything is sent.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using namespace std::chrono_literals;

const std::vector<std::uint16_t> kFarm = {1, 2, 3};
const std::vector<Topic> kPerTurbine = {Topic::kTurbineMeasurement, Topic::kTurbineTrim,
                                        Topic::kFarmReference};

template <class T>
T for_turbine(T sample, std::uint16_t id) {
  sample.turbine_id = id;
  return sample;
}

template <class T>
std::vector<T> of_turbine(const std::vector<T>& samples, std::uint16_t id) {
  std::vector<T> out;
  for (const auto& s : samples)
    if (s.turbine_id == id) out.push_back(s);
  return out;
}

class TransportPartitions : public ::testing::TestWithParam<Pair> {
 protected:
  std::unique_ptr<Bus> make(Vendor vendor, const std::string& name,
                            std::vector<std::uint16_t> turbines) {
    BusOptions o = options(vendor, lease_.id(), name);
    o.turbines = std::move(turbines);
    return make_bus(o);
  }
  DomainLease lease_ = lease_domain();
};

TEST_P(TransportPartitions, AnAgentGetsItsOwnTurbineAndTheOthersGetEveryTurbine) {
  auto plant = make(GetParam().publisher, "plant", kFarm);
  auto agent = make(GetParam().subscriber, "agent-2", {2});
  auto everything = make(GetParam().subscriber, "default-partition", {});
  auto every_turbine = make(GetParam().subscriber, "every-turbine", kFarm);
  Received a = subscribe(*agent, kPerTurbine);
  Received d = subscribe(*everything, kPerTurbine);
  Received e = subscribe(*every_turbine, kPerTurbine);
  for (Topic t : kPerTurbine) plant->advertise(t);
  // Per turbine: each turbine's writer has the default-partition reader and the every-turbine
  // reader, and turbine 2's also the agent; each listed turbine's reader has one writer; the
  // default-partition reader has all three turbines' writers.
  ASSERT_TRUE(eventually([&] {
    for (Topic t : kPerTurbine) {
      if (plant->matched_readers(t) < 2 || agent->matched_writers(t) < 1 ||
          every_turbine->matched_writers(t) < 1 || everything->matched_writers(t) < 3)
        return false;
    }
    return true;
  })) << "discovery did not match every turbine's endpoints";
  for (Topic t : kPerTurbine) {
    EXPECT_EQ(plant->matched_readers(t), 2u) << topic_name(t) << ": the fewest of any turbine";
    EXPECT_EQ(agent->matched_writers(t), 1u) << topic_name(t);
    EXPECT_EQ(every_turbine->matched_writers(t), 1u) << topic_name(t) << ": per turbine";
    EXPECT_EQ(everything->matched_writers(t), 3u) << topic_name(t) << ": every turbine's writer";
  }

  std::vector<TurbineMeasurement> m;
  std::vector<TurbineTrim> trims;
  std::vector<FarmReference> refs;
  for (int step = 0; step < 20; ++step) {
    for (std::uint16_t id : kFarm) {
      m.push_back(for_turbine(measurement(step * 3 + id, step % 2 == 1), id));
      refs.push_back(for_turbine(reference(step * 3 + id), id));
      plant->publish(m.back());
      plant->publish(refs.back());
      if (step == 0) {
        trims.push_back(for_turbine(trim(id), id));
        plant->publish(trims.back());
      }
    }
  }
  const std::size_t all = m.size() + trims.size() + refs.size();
  ASSERT_TRUE(receive_until(*everything, d, [&] { return d.total() >= all; }));
  ASSERT_TRUE(receive_until(*every_turbine, e, [&] { return e.total() >= all; }));
  ASSERT_TRUE(receive_until(*agent, a, [&] { return a.total() >= all / 3; }));
  // Nothing more comes: by now every other turbine's sample would have had its chance.
  EXPECT_EQ(agent->wait(100ms), WaitResult::kTimeout);
  a.take_from(*agent);

  expect_same_sequence(a.measurements, of_turbine(m, 2));
  expect_same_sequence(a.trims, of_turbine(trims, 2));
  expect_same_sequence(a.references, of_turbine(refs, 2));
  // Publish order per turbine (between turbines it is arrival order).
  for (const Received* r : {&d, &e}) {
    EXPECT_EQ(r->total(), all);
    for (std::uint16_t id : kFarm) {
      SCOPED_TRACE("turbine " + std::to_string(id));
      expect_same_sequence(of_turbine(r->measurements, id), of_turbine(m, id));
      expect_same_sequence(of_turbine(r->trims, id), of_turbine(trims, id));
      expect_same_sequence(of_turbine(r->references, id), of_turbine(refs, id));
    }
  }
}

TEST_P(TransportPartitions, OnlyPerTurbineTopicsArePartitioned) {
  auto plant = make(GetParam().subscriber, "plant", kFarm);
  auto agent = make(GetParam().publisher, "agent-2", {2});
  Received p = subscribe(*plant, {Topic::kTurbineCommand, Topic::kTurbineStatus});
  agent->advertise(Topic::kTurbineCommand);
  agent->advertise(Topic::kTurbineStatus);
  ASSERT_TRUE(eventually([&] {
    return agent->matched_readers(Topic::kTurbineCommand) >= 1 &&
           agent->matched_readers(Topic::kTurbineStatus) >= 1 &&
           plant->matched_writers(Topic::kTurbineCommand) >= 1 &&
           plant->matched_writers(Topic::kTurbineStatus) >= 1;
  }));
  // Any turbine id: these topics have one writer, in the default partition.
  const std::vector<TurbineCommand> c = {for_turbine(command(1), 2), for_turbine(command(2), 7)};
  const std::vector<TurbineStatus> s = {for_turbine(status(3), 2)};
  for (const auto& x : c) agent->publish(x);
  for (const auto& x : s) agent->publish(x);
  ASSERT_TRUE(receive_until(*plant, p, [&] { return p.total() >= 3; }));
  expect_same_sequence(p.commands, c);
  expect_same_sequence(p.statuses, s);
}

TEST_P(TransportPartitions, RecordsHaveOneWriterAndOneReaderInTheDefaultPartition) {
  // Like PlantTruth: not per-turbine, so a bus with turbines has one writer and one reader of it
  // in the default partition. The recorder (every turbine listed) and an agent's bus that
  // subscribed both get every block, whatever turbines its entries hold (none of them the
  // plant's here: a record is never refused for its entries' turbines). The plant's bus stands
  // for the farm controller's too (StatusRecord): both list every turbine.
  auto plant = make(GetParam().publisher, "plant", kFarm);
  auto recorder = make(GetParam().subscriber, "recorder", kFarm);
  auto agent = make(GetParam().subscriber, "agent-2", {2});
  const std::vector<Topic> topics = {Topic::kPlantRecord, Topic::kPlantTruth, Topic::kStatusRecord};
  Received r = subscribe(*recorder, topics);
  Received a = subscribe(*agent, topics);
  for (Topic t : topics) plant->advertise(t);
  ASSERT_TRUE(eventually([&] {
    for (Topic t : topics) {
      if (plant->matched_readers(t) < 2 || recorder->matched_writers(t) < 1 ||
          agent->matched_writers(t) < 1)
        return false;
    }
    return true;
  }));
  for (Topic t : topics) {
    EXPECT_EQ(plant->matched_readers(t), 2u) << topic_name(t) << ": one writer, both readers";
    EXPECT_EQ(recorder->matched_writers(t), 1u) << topic_name(t) << ": one reader, one writer";
    EXPECT_EQ(agent->matched_writers(t), 1u) << topic_name(t);
  }
  const std::vector<PlantRecord> records = {plant_record(1), plant_record(2, true),
                                            plant_record(3, false, 2)};
  const std::vector<PlantTruth> truths = {for_turbine(truth(4), 2), for_turbine(truth(5), 77)};
  const std::vector<StatusRecord> status_records = {status_record(6), status_record(7, false, 3)};
  for (const auto& x : records) plant->publish(x);
  for (const auto& x : truths) plant->publish(x);
  for (const auto& x : status_records) plant->publish(x);
  ASSERT_TRUE(receive_until(*recorder, r, [&] { return r.total() >= 7; }));
  ASSERT_TRUE(receive_until(*agent, a, [&] { return a.total() >= 7; }));
  for (const Received* x : {&r, &a}) {
    expect_same_sequence(x->plant_records, records);
    expect_same_sequence(x->truths, truths);
    expect_same_sequence(x->status_records, status_records);
  }
}

TEST_P(TransportPartitions, AWriterWithoutTurbinesReachesEveryReader) {
  // Its writer is in {"", farm.turbine.*}: the default partition's readers and, through the
  // wildcard, every turbine's (an intruder or a test feeding agents, as a plant of any version
  // would).
  auto legacy = make(GetParam().publisher, "no-partitions", {});
  auto agent = make(GetParam().subscriber, "agent-2", {2});
  auto everything = make(GetParam().subscriber, "default-partition", {});
  Received a = subscribe(*agent, {Topic::kFarmReference});
  Received d = subscribe(*everything, {Topic::kFarmReference});
  legacy->advertise(Topic::kFarmReference);
  ASSERT_TRUE(eventually([&] {
    return legacy->matched_readers(Topic::kFarmReference) >= 2 &&
           agent->matched_writers(Topic::kFarmReference) >= 1 &&
           everything->matched_writers(Topic::kFarmReference) >= 1;
  }));
  // Another turbine's sample too: the agent sees (and rejects) what such a writer sends.
  const std::vector<FarmReference> refs = {for_turbine(reference(5), 2),
                                           for_turbine(reference(6), 77)};
  for (const auto& r : refs) legacy->publish(r);
  ASSERT_TRUE(receive_until(*everything, d, [&] { return d.total() >= 2; }));
  ASSERT_TRUE(receive_until(*agent, a, [&] { return a.total() >= 2; }));
  expect_same_sequence(d.references, refs);
  expect_same_sequence(a.references, refs);
  EXPECT_EQ(agent->matched_writers(Topic::kFarmReference), 1u);
  EXPECT_EQ(legacy->matched_readers(Topic::kFarmReference), 2u);
}

TEST_P(TransportPartitions, ASampleOfATurbineNotListedIsRefused) {
  auto plant = make(GetParam().publisher, "plant", kFarm);
  auto everything = make(GetParam().subscriber, "default-partition", {});
  Received d = subscribe(*everything, kPerTurbine);
  for (Topic t : kPerTurbine) plant->advertise(t);
  ASSERT_TRUE(eventually([&] {
    for (Topic t : kPerTurbine)
      if (plant->matched_readers(t) < 1 || everything->matched_writers(t) < 3) return false;
    return true;
  }));
  EXPECT_THROW(plant->publish(for_turbine(measurement(1), 4)), std::invalid_argument);
  EXPECT_THROW(plant->publish(for_turbine(trim(1), 0)), std::invalid_argument);
  EXPECT_THROW(plant->publish(for_turbine(reference(1), 65535)), std::invalid_argument);
  const auto ok = for_turbine(measurement(2), 3);
  plant->publish(ok);
  ASSERT_TRUE(receive_until(*everything, d, [&] { return d.total() >= 1; }));
  EXPECT_EQ(everything->wait(100ms), WaitResult::kTimeout);
  d.take_from(*everything);
  expect_same_sequence(d.measurements, {ok});
  EXPECT_TRUE(d.trims.empty());
  EXPECT_TRUE(d.references.empty());
}

INSTANTIATE_TEST_SUITE_P(Pairs, TransportPartitions, ::testing::ValuesIn(kVendorPairs),
                         [](const auto& info) { return pair_name(info.param); });

TEST(TransportPartitionOptions, PerTurbineTopicsAndPartitionNames) {
  for (Topic t : kAllTopics) {
    const bool per_turbine =
        t == Topic::kTurbineMeasurement || t == Topic::kTurbineTrim || t == Topic::kFarmReference;
    EXPECT_EQ(is_per_turbine(t), per_turbine) << topic_name(t);
  }
  EXPECT_EQ(turbine_partition(7), "farm.turbine.7");
  EXPECT_EQ(turbine_partition(65535), "farm.turbine.65535");
}

TEST(TransportPartitionOptions, ATurbineListedTwiceIsRefusedForEveryVendor) {
  for (Vendor v : {Vendor::kInProcess, Vendor::kFast, Vendor::kCyclone}) {
    SCOPED_TRACE(std::string(to_string(v)));
    BusOptions o = options(v, 0, "twice");
    o.turbines = {3, 1, 3};
    EXPECT_THROW(make_bus(o), std::invalid_argument);
  }
}

}  // namespace
}  // namespace farm::transport::testing
