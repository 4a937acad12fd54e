// One bus at a time, for every adapter: waiting, interrupting, string bounds, subscriptions,
// matching with its own endpoints, and a writer with no reader. Also the options and factory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "transport/bus.h"
#include "transport/detail/network.h"
#include "transport/detail/qos.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using namespace std::chrono_literals;

class TransportBasics : public ::testing::TestWithParam<Vendor> {
 protected:
  std::unique_ptr<Bus> make(const std::string& name = "basics") {
    return make_bus(options(GetParam(), lease_.id(), name));
  }
  DomainLease lease_ = lease_domain();
};

TEST_P(TransportBasics, WaitTimesOutCleanlyWhenNothingArrives) {
  auto bus = make();
  bus->subscribe<TurbineCommand>();
  EXPECT_EQ(bus->wait(0ns), WaitResult::kTimeout);
  EXPECT_EQ(bus->wait(-5s), WaitResult::kTimeout);
  EXPECT_EQ(bus->wait(50ms), WaitResult::kTimeout);
  EXPECT_TRUE(bus->take<TurbineCommand>().empty());
}

TEST_P(TransportBasics, WaitWithoutAnySubscriptionTimesOut) {
  auto bus = make();
  bus->publish(command(1));  // not subscribed: nothing is queued
  EXPECT_EQ(bus->wait(20ms), WaitResult::kTimeout);
}

TEST_P(TransportBasics, OwnSamplesAreDeliveredAndWaitReportsThem) {
  auto bus = make();
  bus->subscribe<TurbineCommand>();
  bus->advertise<TurbineCommand>();
  ASSERT_TRUE(eventually([&] { return bus->matched_readers(Topic::kTurbineCommand) == 1; }));
  bus->publish(command(7));
  EXPECT_EQ(bus->wait(kGenerous), WaitResult::kData);
  Received r = subscribe(*bus, {Topic::kTurbineCommand});
  ASSERT_TRUE(receive_until(*bus, r, [&] { return r.commands.size() == 1; }));
  expect_same(r.commands[0], command(7));
  EXPECT_EQ(bus->wait(0ns), WaitResult::kTimeout) << "taking emptied the queue";
}

TEST_P(TransportBasics, WaitWakesWhenAnotherThreadPublishes) {
  auto bus = make();
  bus->subscribe<PlantTruth>();
  bus->advertise<PlantTruth>();
  ASSERT_TRUE(eventually([&] { return bus->matched_writers(Topic::kPlantTruth) == 1; }));
  std::thread publisher([&] { bus->publish(truth(3)); });
  const WaitResult result = bus->wait(kGenerous);
  publisher.join();
  EXPECT_EQ(result, WaitResult::kData);
}

TEST_P(TransportBasics, InterruptEndsOneWait) {
  auto bus = make();
  bus->subscribe<Stop>();
  std::thread interrupter([&] { bus->interrupt(); });
  const WaitResult result = bus->wait(kGenerous);
  interrupter.join();
  EXPECT_EQ(result, WaitResult::kInterrupted);
  EXPECT_EQ(bus->wait(0ns), WaitResult::kTimeout) << "an interrupt ends one wait only";
  bus->interrupt();
  bus->interrupt();  // interrupts before a wait coalesce
  EXPECT_EQ(bus->wait(kGenerous), WaitResult::kInterrupted);
  EXPECT_EQ(bus->wait(0ns), WaitResult::kTimeout);
}

TEST_P(TransportBasics, StringBoundsAreEnforcedBeforeAnythingIsSent) {
  auto bus = make();
  Received r =
      subscribe(*bus, {Topic::kAnnounce, Topic::kStop, Topic::kStart, Topic::kParticipantReport});
  Announce longest = announce(2);
  longest.run_id = std::string(kMaxStringBytes, 'x');
  bus->publish(longest);  // exactly at the bound: accepted
  ParticipantReport longest_report = report(7);
  longest_report.run_id = std::string(kMaxStringBytes, 'y');
  bus->publish(longest_report);

  Announce too_long = announce(3);
  too_long.vendor = std::string(kMaxStringBytes + 1, 'v');
  EXPECT_THROW(bus->publish(too_long), std::invalid_argument);
  Stop with_nul = stop(4);
  with_nul.reason = std::string("a\0b", 3);
  EXPECT_THROW(bus->publish(with_nul), std::invalid_argument);
  Start long_run = start(5);
  long_run.run_id += "+";
  EXPECT_THROW(bus->publish(long_run), std::invalid_argument);
  ParticipantReport long_report = report(8);
  long_report.run_id = std::string(kMaxStringBytes + 1, 'r');
  EXPECT_THROW(bus->publish(long_report), std::invalid_argument);
  ParticipantReport report_with_nul = report(9);
  report_with_nul.run_id = std::string("run\0", 4);
  EXPECT_THROW(bus->publish(report_with_nul), std::invalid_argument);

  bus->publish(stop(6));
  ASSERT_TRUE(receive_until(
      *bus, r, [&] { return r.announces.size() + r.stops.size() + r.reports.size() >= 3; }));
  expect_same_sequence(r.announces, {longest});
  expect_same_sequence(r.stops, {stop(6)});
  expect_same_sequence(r.reports, {longest_report});
  EXPECT_TRUE(r.starts.empty());
}

TEST_P(TransportBasics, TakeFromATopicNotSubscribedThrows) {
  auto bus = make();
  bus->subscribe<TurbineStatus>();
  EXPECT_NO_THROW(bus->take<TurbineStatus>());
  EXPECT_THROW(bus->take<TurbineMeasurement>(), std::logic_error);
  std::vector<Stop> stops;
  EXPECT_THROW(bus->take_into(stops), std::logic_error);
  EXPECT_THROW(bus->take<TurbineTrim>(), std::logic_error);
  EXPECT_THROW(bus->take<FarmStatus>(), std::logic_error);
  EXPECT_THROW(bus->take<PlantRecord>(), std::logic_error);
  EXPECT_THROW(bus->take<StatusRecord>(), std::logic_error);
  EXPECT_THROW(bus->take<ParticipantReport>(), std::logic_error);
}

TEST_P(TransportBasics, MatchedCountsFollowTheEndpoints) {
  auto bus = make();
  EXPECT_EQ(bus->matched_readers(Topic::kFarmReference), 0u);
  EXPECT_EQ(bus->matched_writers(Topic::kFarmReference), 0u);
  bus->subscribe<FarmReference>();
  bus->subscribe<FarmReference>();  // idempotent
  bus->advertise<FarmReference>();
  bus->advertise<FarmReference>();
  EXPECT_TRUE(eventually([&] {
    return bus->matched_readers(Topic::kFarmReference) == 1 &&
           bus->matched_writers(Topic::kFarmReference) == 1;
  }));
  EXPECT_EQ(bus->matched_readers(Topic::kTurbineCommand), 0u);
}

TEST_P(TransportBasics, AWriterWithoutReadersNeverBlocks) {
  // More samples of one instance than the writer's KEEP_ALL limit (256): with nobody to
  // acknowledge them they must be discarded, not block publish for 10 s and throw.
  auto bus = make();
  bus->advertise<TurbineMeasurement>();
  for (int i = 0; i < 600; ++i) {
    TurbineMeasurement m = measurement(1);
    m.step = i;
    ASSERT_NO_THROW(bus->publish(m)) << "sample " << i;
  }
}

TEST_P(TransportBasics, OptionsAreKept) {
  BusOptions o = options(GetParam(), lease_.id(), "kept");
  auto bus = make_bus(o);
  EXPECT_EQ(bus->options().vendor, GetParam());
  EXPECT_EQ(bus->options().domain_id, lease_.id());
  EXPECT_EQ(bus->options().participant_name, "kept");
  EXPECT_EQ(bus->options().network, Network::kLoopback);
}

// The lines of /proc/self/maps that map a file of /dev/shm.
std::vector<std::string> shared_memory_mappings() {
  std::ifstream maps("/proc/self/maps");
  EXPECT_TRUE(maps) << "cannot read /proc/self/maps";
  std::vector<std::string> shared;
  for (std::string line; std::getline(maps, line);)
    if (line.find("/dev/shm/") != std::string::npos) shared.push_back(line.substr(line.find('/')));
  std::sort(shared.begin(), shared.end());
  return shared;
}

// Every sample goes over UDP (network.h): no adapter maps shared memory. Fast DDS would
// otherwise use its data-sharing delivery for the unkeyed topics (Start, Stop, FarmStatus) and
// its shared-memory transport, whose files in /dev/shm outlive a killed process. Compared with
// what the process mapped before the bus, so that another library's mappings do not count.
TEST_P(TransportBasics, NoEndpointMapsSharedMemory) {
  const std::vector<std::string> before = shared_memory_mappings();
  auto bus = make();
  Received r = subscribe(*bus, {kAllTopics.begin(), kAllTopics.end()});
  for (Topic t : kAllTopics) bus->advertise(t);
  ASSERT_TRUE(eventually([&] {
    return bus->matched_readers(Topic::kStart) == 1 && bus->matched_readers(Topic::kStop) == 1 &&
           bus->matched_readers(Topic::kFarmStatus) == 1;
  }));
  bus->publish(start(3));
  bus->publish(stop(4));
  bus->publish(farm_status(5));
  ASSERT_TRUE(receive_until(*bus, r, [&] {
    return r.starts.size() == 1 && r.stops.size() == 1 && r.farm_statuses.size() == 1;
  }));
  std::vector<std::string> added;
  const std::vector<std::string> after = shared_memory_mappings();
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(),
                      std::back_inserter(added));
  EXPECT_TRUE(added.empty()) << added.size() << " mappings of /dev/shm, the first: "
                             << (added.empty() ? "" : added.front());
}

INSTANTIATE_TEST_SUITE_P(Vendors, TransportBasics,
                         ::testing::Values(Vendor::kInProcess, Vendor::kFast, Vendor::kCyclone),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// ---- options and factory ------------------------------------------------------------------------

TEST(TransportOptions, NamesParseBothWays) {
  for (Vendor v : {Vendor::kInProcess, Vendor::kFast, Vendor::kCyclone}) {
    EXPECT_EQ(parse_vendor(to_string(v)), v);
  }
  for (Network n : {Network::kLoopback, Network::kPeers, Network::kMulticast}) {
    EXPECT_EQ(parse_network(to_string(n)), n);
  }
  EXPECT_THROW(parse_vendor("opensplice"), std::invalid_argument);
  EXPECT_THROW(parse_network("lo"), std::invalid_argument);
  EXPECT_EQ(topic_name(Topic::kTurbineStatus), "farm/TurbineStatus");
  EXPECT_TRUE(is_run_control(Topic::kStart));
  EXPECT_FALSE(is_run_control(Topic::kTurbineCommand));
}

TEST(TransportOptions, EveryTopicHasItsWireNameAndQosClass) {
  // The names and QoS classes of idl/farm.idl's header, which programs of other languages and
  // vendors rely on. kAllTopics lists each topic once.
  struct Expected {
    Topic topic;
    std::string_view name;
    bool run_control;
  };
  const std::vector<Expected> expected = {
      {Topic::kTurbineMeasurement, "farm/TurbineMeasurement", false},
      {Topic::kTurbineCommand, "farm/TurbineCommand", false},
      {Topic::kTurbineStatus, "farm/TurbineStatus", false},
      {Topic::kFarmReference, "farm/FarmReference", false},
      {Topic::kPlantTruth, "farm/PlantTruth", false},
      {Topic::kTurbineTrim, "farm/TurbineTrim", false},
      {Topic::kFarmStatus, "farm/FarmStatus", false},
      {Topic::kPlantRecord, "farm/PlantRecord", false},
      {Topic::kStatusRecord, "farm/StatusRecord", false},
      {Topic::kAnnounce, "farm/Announce", true},
      {Topic::kStart, "farm/Start", true},
      {Topic::kStop, "farm/Stop", true},
      {Topic::kParticipantReport, "farm/ParticipantReport", true},
  };
  ASSERT_EQ(expected.size(), kTopicCount);
  for (const auto& e : expected) {
    SCOPED_TRACE(std::string(e.name));
    EXPECT_EQ(topic_name(e.topic), e.name);
    EXPECT_EQ(is_run_control(e.topic), e.run_control);
    EXPECT_EQ(std::count(kAllTopics.begin(), kAllTopics.end(), e.topic), 1);
  }
  EXPECT_EQ(topic_of<TurbineTrim>, Topic::kTurbineTrim);
  EXPECT_EQ(topic_of<FarmStatus>, Topic::kFarmStatus);
  EXPECT_EQ(topic_of<PlantRecord>, Topic::kPlantRecord);
  EXPECT_EQ(topic_of<StatusRecord>, Topic::kStatusRecord);
  EXPECT_EQ(topic_of<ParticipantReport>, Topic::kParticipantReport);
}

TEST(TransportOptions, PlantAndStatusRecordsHaveThePerStepQosInBothModes) {
  // farm.idl's table: PlantRecord and StatusRecord are per-step data like PlantTruth, FarmStatus
  // and TurbineCommand (every vendor's endpoints are made from detail::topic_qos), in lock-step
  // mode (VOLATILE, KEEP_ALL) and in real-time mode (VOLATILE, writers KEEP_LAST).
  for (const auto& [real_time, record] :
       {std::pair{false, Topic::kPlantRecord}, std::pair{true, Topic::kPlantRecord},
        std::pair{false, Topic::kStatusRecord}, std::pair{true, Topic::kStatusRecord}}) {
    SCOPED_TRACE(std::string(topic_name(record)) + (real_time ? ", real time" : ", lock-step"));
    const detail::TopicQos q = detail::topic_qos(record, real_time);
    EXPECT_FALSE(q.transient_local);
    EXPECT_EQ(q.writer_keep_all, !real_time);
    if (real_time) {
      EXPECT_EQ(q.writer_depth, detail::kRealTimeDepth);
    }
    EXPECT_TRUE(q.reader_keep_all);
    EXPECT_EQ(q.max_samples_per_instance, detail::kMaxSamplesPerInstance);
    for (Topic other : {Topic::kPlantTruth, Topic::kFarmStatus, Topic::kTurbineCommand}) {
      SCOPED_TRACE(std::string(topic_name(other)));
      const detail::TopicQos o = detail::topic_qos(other, real_time);
      EXPECT_EQ(q.transient_local, o.transient_local);
      EXPECT_EQ(q.writer_keep_all, o.writer_keep_all);
      EXPECT_EQ(q.writer_depth, o.writer_depth);
      EXPECT_EQ(q.reader_keep_all, o.reader_keep_all);
      EXPECT_EQ(q.max_samples_per_instance, o.max_samples_per_instance);
    }
  }
}

TEST(TransportOptions, BadOptionsAreRefusedForEveryVendor) {
  for (Vendor v : {Vendor::kInProcess, Vendor::kFast, Vendor::kCyclone}) {
    SCOPED_TRACE(std::string(to_string(v)));
    BusOptions o = options(v, 0, "bad");
    o.domain_id = kMaxDomainId + 1;
    EXPECT_THROW(make_bus(o), std::invalid_argument);
    o.domain_id = -1;
    EXPECT_THROW(make_bus(o), std::invalid_argument);
    o.domain_id = kMaxDomainId;
    o.participants_per_host = kMaxParticipantsPerHost;  // ports past 65535 in domain 232
    EXPECT_THROW(make_bus(o), std::invalid_argument);
    o.participants_per_host = 0;
    EXPECT_THROW(make_bus(o), std::invalid_argument);
    o = options(v, 0, std::string(kMaxStringBytes + 1, 'n'));
    EXPECT_THROW(make_bus(o), std::invalid_argument);
    o = options(v, 0, "no peers");
    o.network = Network::kPeers;
    EXPECT_THROW(make_bus(o), std::invalid_argument);
  }
}

TEST(TransportOptions, PeersNetworkBusesAreMade) {
  DomainLease lease = lease_domain();
  for (Vendor v : {Vendor::kFast, Vendor::kCyclone}) {
    SCOPED_TRACE(std::string(to_string(v)));
    BusOptions o = options(v, lease.id(), "peers");
    o.network = Network::kPeers;
    o.peers = {"127.0.0.1", "localhost"};
    std::unique_ptr<Bus> bus;
    ASSERT_NO_THROW(bus = make_bus(o));
    bus->subscribe<Announce>();
    bus->advertise<Announce>();
  }
}

TEST(TransportOptions, TwoCycloneBusesInOneProcessShareTheDomainOnlyWithTheSameNetwork) {
  DomainLease lease = lease_domain();
  auto a = make_bus(options(Vendor::kCyclone, lease.id(), "a"));
  auto b = make_bus(options(Vendor::kCyclone, lease.id(), "b"));
  BusOptions other = options(Vendor::kCyclone, lease.id(), "c");
  other.network = Network::kPeers;
  other.peers = {"127.0.0.1"};
  EXPECT_THROW(make_bus(other), std::invalid_argument);
  a.reset();
  b.reset();
  // Every bus of the domain is gone, so the domain can be made again with another network.
  EXPECT_NO_THROW(make_bus(other));
}

// The Fast DDS adapter picks its lock-step repair timings from this (qos.h): it must say
// exactly whether the kernel's cap, net.core.rmem_max, lets a socket have the buffer asked for.
TEST(TransportOptions, ReceiveBufferGrantedFollowsTheKernelCap) {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  long cap = 0;
  ASSERT_TRUE(in >> cap) << "cannot read /proc/sys/net/core/rmem_max";
  if (cap >= (1L << 30)) GTEST_SKIP() << "rmem_max " << cap << " is beyond what SO_RCVBUF takes";
  const auto cap_bytes = static_cast<std::uint32_t>(cap);
  EXPECT_TRUE(detail::receive_buffer_granted(cap_bytes));
  EXPECT_FALSE(detail::receive_buffer_granted(cap_bytes + 1));
  EXPECT_TRUE(detail::receive_buffer_granted(4096));
  EXPECT_EQ(detail::receive_buffer_granted(detail::kSocketReceiveBufferBytes),
            static_cast<std::uint32_t>(cap) >= detail::kSocketReceiveBufferBytes);
}

// ---- domain leases ----------------------------------------------------------------------------

TEST(TransportDomainLease, AHeldIdIsNotHandedOutAgainUntilReleased) {
  DomainLease held = lease_domain();
  const int id = held.id();
  EXPECT_GE(id, kTestDomainFirst);
  EXPECT_LE(id, kTestDomainLast);
  EXPECT_THROW(DomainLease::acquire(id, id), std::runtime_error);
  DomainLease other = lease_domain();
  EXPECT_NE(other.id(), id);
  DomainLease moved = std::move(held);
  EXPECT_EQ(moved.id(), id);
  EXPECT_THROW(DomainLease::acquire(id, id), std::runtime_error);
  moved = std::move(other);  // releases id
  EXPECT_EQ(DomainLease::acquire(id, id).id(), id);
}

TEST(TransportDomainLease, RangesAreChecked) {
  EXPECT_THROW(DomainLease::acquire(5, 4), std::invalid_argument);
  EXPECT_THROW(DomainLease::acquire(-1, 3), std::invalid_argument);
  EXPECT_THROW(DomainLease::acquire(200, kMaxDomainId + 1), std::invalid_argument);
  EXPECT_LE(kRunDomainLast, kTestDomainFirst - 1);
}

// Every port a leased domain can use (its RTPS block, up to the last participant index) lies
// below Linux's ephemeral ports, so that no socket bound to port 0 can hold one (domain_lease.h).
TEST(TransportDomainLease, LeasedDomainsKeepTheirPortsBelowTheEphemeralRange) {
  constexpr int kFirstEphemeralPort = 32768;
  EXPECT_GT(kRunDomainFirst, 0);  // 0 is everyone's default
  EXPECT_LE(kRunDomainFirst, kRunDomainLast);
  EXPECT_LE(kTestDomainFirst, kTestDomainLast);
  for (int last : {kRunDomainLast, kTestDomainLast}) {
    EXPECT_LT(detail::discovery_port(last, kMaxParticipantsPerHost - 1) + 1, kFirstEphemeralPort);
  }
  EXPECT_GE(detail::discovery_port(kLastDomainBelowEphemeralPorts + 1, kMaxParticipantsPerHost - 1),
            kFirstEphemeralPort);
}

}  // namespace
}  // namespace farm::transport::testing
