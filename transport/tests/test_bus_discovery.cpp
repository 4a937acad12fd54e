// Hub-only discovery (BusOptions::participant_index, announce_to) for every vendor pair: an
// "agent" that announces itself to one fixed index only (its "hub") is discovered by the hub
// that owns the index, whichever of the two starts first, and by a bystander that probes every
// index and that the agent never announced itself to (the agent answers whoever announces
// itself to it); two agents that announce themselves only to the hub never match each other,
// which is what keeps a farm's discovery linear in its turbines. A fixed index whose port is
// taken fails with a message naming the index and the ports (Cyclone DDS; Fast DDS moves).
//
// Each agent is a child process, as in a farm (and Cyclone DDS has one configuration per domain
// and process, so an agent and a hub of Cyclone cannot share one). Every child is forked before
// this process creates any DDS entity (a child would inherit the middleware's state without its
// threads); it waits `start_delay`, makes its bus, publishes a numbered TurbineStatus every
// 20 ms for its lifetime, then writes its matched counts to a pipe and exits.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "transport/bus.h"
#include "transport/detail/network.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using namespace std::chrono_literals;

constexpr int kHubIndex = 5;

struct AgentCounts {
  std::uint32_t matched_readers = 0;  // of its TurbineStatus writer
  std::uint32_t matched_writers = 0;  // of its TurbineStatus reader
};

class AgentProcess {
 public:
  AgentProcess(Vendor vendor, int domain, int seed, std::chrono::milliseconds start_delay) {
    int counts_pipe[2], stop_pipe[2];
    if (::pipe(counts_pipe) != 0 || ::pipe(stop_pipe) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::close(counts_pipe[0]);
      ::close(stop_pipe[1]);
      AgentCounts counts;
      int rc = 0;
      try {
        std::this_thread::sleep_for(start_delay);
        BusOptions o = options(vendor, domain, "agent-" + std::to_string(seed));
        o.announce_to = {kHubIndex};
        auto bus = make_bus(o);
        bus->advertise(Topic::kTurbineStatus);
        bus->subscribe(Topic::kTurbineStatus);
        // Until the test says stop (or its parent is long gone): no deadline of its own, so a
        // slow discovery under load is waited for, not failed.
        const auto end = std::chrono::steady_clock::now() + 4 * kGenerous;
        pollfd stop{stop_pipe[0], POLLIN, 0};
        while (::poll(&stop, 1, 20) == 0 && std::chrono::steady_clock::now() < end)
          bus->publish(status(seed));
        counts.matched_readers =
            static_cast<std::uint32_t>(bus->matched_readers(Topic::kTurbineStatus));
        counts.matched_writers =
            static_cast<std::uint32_t>(bus->matched_writers(Topic::kTurbineStatus));
      } catch (...) {
        rc = 2;
      }
      if (::write(counts_pipe[1], &counts, sizeof counts) != sizeof counts) rc = 3;
      ::_exit(rc);  // no gtest or static teardown in the child
    }
    ::close(counts_pipe[1]);
    ::close(stop_pipe[0]);
    counts_fd_ = counts_pipe[0];
    stop_fd_ = stop_pipe[1];
  }
  ~AgentProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    for (int fd : {counts_fd_, stop_fd_})
      if (fd >= 0) ::close(fd);
  }
  // Stops the child and waits for its end: its counts, or nothing if it failed.
  std::optional<AgentCounts> finish() {
    // A byte, not the end of the pipe: a sibling forked later holds a copy of this end.
    const char stop = 1;
    const bool sent = ::write(stop_fd_, &stop, 1) == 1;
    ::close(stop_fd_);
    stop_fd_ = -1;
    if (!sent) return std::nullopt;
    AgentCounts counts;
    const bool read_all = ::read(counts_fd_, &counts, sizeof counts) == sizeof counts;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (!read_all || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
    return counts;
  }

 private:
  pid_t pid_ = -1;
  int counts_fd_ = -1;
  int stop_fd_ = -1;
};

// The agent's status writer had its own reader and one other (`who`) when it was stopped.
void expect_read_by_one_other(AgentProcess& agent, const std::string& who) {
  const auto counts = agent.finish();
  ASSERT_TRUE(counts) << "the agent process failed";
  EXPECT_EQ(counts->matched_readers, 2u) << "its own reader and the " << who << "'s";
}

class TransportDiscovery : public ::testing::TestWithParam<Pair> {
 protected:
  Vendor hub_vendor() const { return GetParam().subscriber; }
  Vendor agent_vendor() const { return GetParam().publisher; }
  std::unique_ptr<Bus> hub() {
    BusOptions o = options(hub_vendor(), lease_.id(), "hub");
    o.participant_index = kHubIndex;
    auto bus = make_bus(o);
    bus->subscribe(Topic::kTurbineStatus);
    return bus;
  }
  // A bus with the default discovery: it announces itself to every index.
  std::unique_ptr<Bus> bystander() {
    auto bus = make_bus(options(hub_vendor(), lease_.id(), "bystander"));
    bus->subscribe(Topic::kTurbineStatus);
    return bus;
  }
  // Waits until `reader` has the agent's status of `seed`, unchanged.
  static void expect_status_of(Bus& reader, int seed) {
    std::vector<TurbineStatus> got;
    ASSERT_TRUE(eventually([&] {
      reader.take_into(got);
      return !got.empty();
    })) << "nothing arrived from the agent";
    expect_same(got.front(), status(seed));
  }
  DomainLease lease_ = lease_domain();
};

TEST_P(TransportDiscovery, TheHubFindsAnAgentThatStartedBeforeIt) {
  AgentProcess agent(agent_vendor(), lease_.id(), 11, 0s);
  // The agent's announcements to the hub's index go nowhere until the hub exists.
  std::this_thread::sleep_for(1s);
  auto h = hub();
  expect_status_of(*h, 11);
  expect_read_by_one_other(agent, "hub");
}

TEST_P(TransportDiscovery, AnAgentFindsTheHubThatStartedBeforeIt) {
  AgentProcess agent(agent_vendor(), lease_.id(), 12, 1s);
  auto h = hub();
  expect_status_of(*h, 12);
  expect_read_by_one_other(agent, "hub");
}

TEST_P(TransportDiscovery, AParticipantThatProbesEveryIndexFindsAnAgent) {
  // The agent announces itself to the hub's index only, where nobody is: the bystander finds it
  // because it announces itself to the agent's index and the agent answers.
  AgentProcess agent(agent_vendor(), lease_.id(), 13, 0s);
  auto b = bystander();
  expect_status_of(*b, 13);
  expect_read_by_one_other(agent, "bystander");
}

TEST_P(TransportDiscovery, TwoAgentsOfOneHubNeverMatch) {
  // Neither agent ever announces itself to the other. Each agent's writer has its own reader
  // and the hub's; its reader has its own writer only.
  AgentProcess a(agent_vendor(), lease_.id(), 14, 0s);
  AgentProcess b(agent_vendor(), lease_.id(), 15, 0s);
  auto h = hub();
  std::vector<TurbineStatus> got;
  ASSERT_TRUE(eventually([&] {
    h->take_into(got);
    bool from_a = false, from_b = false;
    for (const auto& s : got) {
      from_a = from_a || s.turbine_id == status(14).turbine_id;
      from_b = from_b || s.turbine_id == status(15).turbine_id;
    }
    return from_a && from_b;
  })) << "the hub did not hear from both agents";
  // Time for a mistaken match to show: both vendors repeat their first announcements within
  // 2 s (Fast DDS five times 100 ms apart; Cyclone DDS answers at once). It can only hide a
  // failure under load, never make one.
  std::this_thread::sleep_for(2s);
  const auto ca = a.finish();
  const auto cb = b.finish();
  ASSERT_TRUE(ca && cb) << "an agent process failed";
  EXPECT_EQ(ca->matched_readers, 2u) << "agent a's status: its own reader and the hub's";
  EXPECT_EQ(cb->matched_readers, 2u) << "agent b's status: its own reader and the hub's";
  EXPECT_EQ(ca->matched_writers, 1u) << "agent a's reader: its own writer only";
  EXPECT_EQ(cb->matched_writers, 1u) << "agent b's reader: its own writer only";
}

TEST(TransportDiscoveryOptions, AFixedIndexWhosePortIsTakenNamesTheIndexAndThePorts) {
  const DomainLease lease = lease_domain();
  // Another process's socket on the discovery port of index 3 (a plain one: no DDS needed).
  const int port = detail::discovery_port(lease.id(), 3);
  const int holder = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(holder, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "port " << port;
  BusOptions o = options(Vendor::kCyclone, lease.id(), "late");
  o.participant_index = 3;
  try {
    (void)make_bus(o);
    ADD_FAILURE() << "a bus was made on a taken port";
  } catch (const std::runtime_error& e) {
    const std::string expected = "participant index 3 needs UDP ports " + std::to_string(port) +
                                 " and " + std::to_string(port + 1);
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  ::close(holder);
}

TEST(TransportDiscoveryOptions, IndicesOutsideTheProbedRangeAreRefused) {
  BusOptions o = options(Vendor::kCyclone, 1, "x");
  o.participants_per_host = 8;
  o.participant_index = 8;
  try {
    (void)make_bus(o);
    FAIL() << "participant index 8 of 8 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "participant index 8 is outside 0..7 (participants_per_host 8)");
  }
  o.participant_index = kAutoParticipantIndex;
  o.announce_to = {3, -2};
  try {
    (void)make_bus(o);
    FAIL() << "announce_to -2 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "announce_to participant index -2 is outside 0..7 (participants_per_host 8)");
  }
  o.announce_to = {3};
  o.network = Network::kMulticast;
  EXPECT_THROW((void)make_bus(o), std::invalid_argument) << "announce_to with multicast";
}

// The DDS pairs only: in-process has no discovery, and no bus across processes.
std::vector<Pair> dds_pairs() {
  std::vector<Pair> out;
  for (const auto& p : kVendorPairs)
    if (p.publisher != Vendor::kInProcess) out.push_back(p);
  return out;
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, TransportDiscovery, ::testing::ValuesIn(dds_pairs()),
                         [](const auto& info) { return pair_name(info.param); });

}  // namespace
}  // namespace farm::transport::testing
