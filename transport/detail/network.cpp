#include "transport/detail/network.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "transport/detail/qos.h"

namespace farm::transport::detail {
namespace {

// RTPS well-known ports (DDSI-RTPS 9.6.1.1): PB + DG d + d1 + PG i, with PB 7400, DG 250,
// PG 2; user unicast (d3 = 11) is the highest a participant binds.
constexpr long kPortBase = 7400;
constexpr long kDomainGain = 250;
constexpr long kDiscoveryUnicastOffset = 10;
constexpr long kUserUnicastOffset = 11;
constexpr long kParticipantGain = 2;

// A secured Cyclone participant sends its first pre-emptive ACKNACK to a newly matched writer
// this long after matching it (Cyclone's default: 10 ms). The first one a secured participant
// sends is its volatile secure reader's, protected (SEC_PREFIX), to the remote participant it is
// finishing the handshake with; Cyclone 0.10 packs it into one datagram with the handshake's
// final message whenever both wait in its send queue together, as on a loaded machine. Fast DDS
// 2.9.1 cannot decode that submessage yet (it learns the keys from the final message) and drops
// the whole datagram (MessageReceiver::processCDRMsg returns on the first undecodable
// submessage), and with RTPS protection Cyclone never sends the final message again: the pair
// never matches and the run fails at start (docs/security.md, "Vendors"). The pre-emptive
// ACKNACK only asks a writer for a HEARTBEAT, and the writers of both vendors send one as soon as
// they match a reader (Cyclone's writer_add_connection, Fast DDS's matched_reader_add), so
// sending it later delays nothing.
constexpr std::chrono::milliseconds kSecuredPreemptiveAckDelay{1000};

std::string resolve_ipv4(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw std::invalid_argument("DDS peer '" + host +
                                "' does not resolve to an IPv4 address: " + ::gai_strerror(rc));
  }
  char text[INET_ADDRSTRLEN] = {};
  const auto* in = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  const bool ok = ::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) != nullptr;
  ::freeaddrinfo(found);
  if (!ok) throw std::invalid_argument("DDS peer '" + host + "': address conversion failed");
  return text;
}

}  // namespace

int discovery_port(int domain_id, int participant_index) {
  return static_cast<int>(kPortBase + kDomainGain * domain_id + kDiscoveryUnicastOffset +
                          kParticipantGain * participant_index);
}

void validate_options(const BusOptions& o) {
  if (o.domain_id < 0 || o.domain_id > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(o.domain_id) + " is outside 0.." +
                                std::to_string(kMaxDomainId));
  }
  if (o.participants_per_host < 1 || o.participants_per_host > kMaxParticipantsPerHost) {
    throw std::invalid_argument("participants_per_host " + std::to_string(o.participants_per_host) +
                                " is outside 1.." + std::to_string(kMaxParticipantsPerHost));
  }
  const long highest_port = kPortBase + kDomainGain * o.domain_id + kUserUnicastOffset +
                            kParticipantGain * (o.participants_per_host - 1);
  if (highest_port > 65535) {
    throw std::invalid_argument(
        "DDS domain " + std::to_string(o.domain_id) + " with " +
        std::to_string(o.participants_per_host) + " participants per host needs UDP port " +
        std::to_string(highest_port) + " (> 65535): use a lower domain id or fewer participants");
  }
  const auto check_index = [&](int i, const char* what) {
    if (i < 0 || i >= o.participants_per_host) {
      throw std::invalid_argument(std::string(what) + " " + std::to_string(i) + " is outside 0.." +
                                  std::to_string(o.participants_per_host - 1) +
                                  " (participants_per_host " +
                                  std::to_string(o.participants_per_host) + ")");
    }
  };
  if (o.participant_index != kAutoParticipantIndex)
    check_index(o.participant_index, "participant index");
  for (int i : o.announce_to) check_index(i, "announce_to participant index");
  if (!o.announce_to.empty() && o.network == Network::kMulticast) {
    throw std::invalid_argument(
        "announce_to needs unicast discovery (network loopback or peers), not multicast");
  }
  if (o.participant_name.size() > kMaxStringBytes ||
      o.participant_name.find('\0') != std::string::npos) {
    throw std::invalid_argument("participant name '" + o.participant_name +
                                "' is longer than 64 bytes or holds a NUL");
  }
  auto ids = o.turbines;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) {
    throw std::invalid_argument("BusOptions::turbines lists turbine " +
                                std::to_string(*std::adjacent_find(ids.begin(), ids.end())) +
                                " twice");
  }
  if (o.network == Network::kPeers && o.peers.empty()) {
    throw std::invalid_argument("network 'peers' needs at least one peer");
  }
}

std::vector<std::string> resolved_peers(const BusOptions& o) {
  switch (o.network) {
    case Network::kLoopback:
      return {"127.0.0.1"};
    case Network::kPeers: {
      std::vector<std::string> out;
      for (const auto& p : o.peers) out.push_back(resolve_ipv4(p));
      return out;
    }
    case Network::kMulticast:
      return {};
  }
  return {};
}

std::string cyclone_config_xml(const BusOptions& o) {
  std::string general;
  std::string discovery;
  // Cyclone 0.10 probes a port-less peer on indices 0..MaxAutoParticipantIndex-1 (its
  // add_peer_addresses loop stops short of the maximum: the configuration trace lists the ports),
  // so the maximum is participants_per_host to probe 0..participants_per_host-1, as Fast DDS's
  // maxInitialPeersRange does. (A participant with a fixed index at the top of the range, as
  // farmsim run's recorder, was otherwise found only by its own periodic announcement.)
  const std::string max_index = std::to_string(o.participants_per_host);
  const std::string index = o.participant_index == kAutoParticipantIndex
                                ? std::string("auto")
                                : std::to_string(o.participant_index);
  // A peer without a port is probed on every index below MaxAutoParticipantIndex; with one, on
  // that port only. (An automatic index could now be participants_per_host itself, outside the
  // range, but only if every index below it were taken.)
  auto peers_xml = [&] {
    std::string s = "<Peers>";
    for (const auto& p : resolved_peers(o)) {
      if (o.announce_to.empty()) s += "<Peer address=\"" + p + "\"/>";
      for (int i : o.announce_to)
        s += "<Peer address=\"" + p + ":" + std::to_string(discovery_port(o.domain_id, i)) + "\"/>";
    }
    return s + "</Peers>";
  };
  switch (o.network) {
    case Network::kLoopback:
      general =
          "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
          "<AllowMulticast>false</AllowMulticast>";
      discovery = "<ParticipantIndex>" + index + "</ParticipantIndex><MaxAutoParticipantIndex>" +
                  max_index + "</MaxAutoParticipantIndex>" + peers_xml();
      break;
    case Network::kPeers:
      general = "<AllowMulticast>false</AllowMulticast>";
      discovery = "<ParticipantIndex>" + index + "</ParticipantIndex><MaxAutoParticipantIndex>" +
                  max_index + "</MaxAutoParticipantIndex>" + peers_xml();
      break;
    case Network::kMulticast:
      general = "<AllowMulticast>true</AllowMulticast>";
      if (o.participant_index != kAutoParticipantIndex)
        discovery = "<ParticipantIndex>" + index + "</ParticipantIndex>";
      break;
  }
  // ManySocketsMode none: no extra unicast socket on a kernel-chosen port per participant. Such a
  // port can be another domain's well-known discovery port (domains above 100 have theirs in the
  // ephemeral range), and then two runs on one host found each other across domains.
  // WriteBatch: a write is sent when the adapter flushes its writer (cyclone_bus.cpp: at once,
  // except within Bus::publish_all), so a batch of one writer's samples shares datagrams.
  // AckDelay 0: a reader answers a heartbeat that asks for an acknowledgement at once. With the
  // 10 ms default it stays silent if it has received nothing new since an acknowledgement less
  // than 10 ms old (the rule for a pure acknowledgement in upstream Cyclone's ddsi_acknack.c; the
  // Debian 0.10 build's source was not at hand), and a lock-step step is shorter than
  // that, so a writer learnt later that its samples had arrived. The datagrams per step stay as
  // they were; NACKs (repairs) keep their own NackDelay. Measured with the same binaries,
  // alternately: 100 turbines 0.75-0.99 of the step time, every
  // process using less CPU; 1 and 10 turbines faster in most runs.
  // Lock-step: an hour's participant lease, announcements as often as with the default
  // (qos.h, kLockStepParticipantLease).
  if (!o.real_time) {
    discovery += "<LeaseDuration>" + std::to_string(kLockStepParticipantLease.count()) +
                 "s</LeaseDuration><SPDPInterval>" + std::to_string(kCycloneSpdpInterval.count()) +
                 "s</SPDPInterval>";
  }
  const std::string preemptive_ack =
      o.security ? "<PreEmptiveAckDelay>" + std::to_string(kSecuredPreemptiveAckDelay.count()) +
                       "ms</PreEmptiveAckDelay>"
                 : std::string();
  return "<CycloneDDS><Domain Id=\"any\"><General>" + general + "</General><Discovery>" +
         discovery +
         "</Discovery><Compatibility><ManySocketsMode>none</ManySocketsMode></Compatibility>"
         "<Internal><WriteBatch>true</WriteBatch><AckDelay>0ms</AckDelay><WriterLingerDuration>" +
         std::to_string(kWriterLinger.count()) + "s</WriterLingerDuration>" + preemptive_ack +
         "</Internal></Domain></CycloneDDS>";
}

bool receive_buffer_granted(std::uint32_t bytes) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  const int wanted = static_cast<int>(bytes);
  int granted = 0;
  socklen_t length = sizeof granted;
  const bool ok = ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &wanted, sizeof wanted) == 0 &&
                  ::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &granted, &length) == 0;
  ::close(fd);
  // Linux reports twice what it granted (the doubled value includes its bookkeeping).
  return ok && granted / 2 >= wanted;
}

}  // namespace farm::transport::detail
