#pragma once
// Network settings shared by the DDS adapters, so that Fast DDS and Cyclone DDS get the same
// picture: which addresses to use and which peers to probe.
//
// kLoopback: both vendors send, receive and announce on 127.0.0.1 only; multicast is off (Linux
//   lo cannot multicast, and Cyclone turns it off there); discovery is unicast to 127.0.0.1,
//   probing participant indices 0..participants_per_host-1 (Fast DDS maxInitialPeersRange,
//   Cyclone MaxAutoParticipantIndex). Both vendors must be restricted the same way, or
//   discovery fails one way (docs/protocol.md, "Discovery").
// kPeers: default interfaces, unicast discovery to the listed hosts (same probing range).
//   Cyclone turns multicast off; Fast DDS keeps its multicast discovery in addition.
// kMulticast: the vendors' defaults (default interface, SPDP multicast), UDP only.
// Fast DDS never uses shared memory, neither its shared-memory transport nor its data-sharing
// delivery: they work only Fast<->Fast, and their files in /dev/shm outlive a killed process.
#include <cstdint>
#include <string>
#include <vector>

#include "transport/bus.h"

namespace farm::transport::detail {

// Throws std::invalid_argument for options no adapter can honour.
void validate_options(const BusOptions& options);

// The peers to probe as dotted IPv4 addresses: 127.0.0.1 for kLoopback, the resolved
// options.peers for kPeers (throws std::invalid_argument naming a host that does not resolve),
// none for kMulticast.
std::vector<std::string> resolved_peers(const BusOptions& options);

// A participant's unicast discovery (metatraffic) port, DDSI-RTPS 9.6.1.1: 7400 + 250 d + 10 + 2 i.
int discovery_port(int domain_id, int participant_index);

// The Cyclone DDS configuration (XML) for these options, for dds_create_domain().
std::string cyclone_config_xml(const BusOptions& options);

// Whether the kernel gives a UDP socket the receive buffer of `bytes` that the adapters ask for
// (Linux caps SO_RCVBUF at net.core.rmem_max; Debian's default is 208 KiB). Asks on a socket of
// its own.
bool receive_buffer_granted(std::uint32_t bytes);

}  // namespace farm::transport::detail
