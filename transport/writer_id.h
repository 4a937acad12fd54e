#pragma once
// WriterId: who wrote a received sample, as the middleware says (never as the sample says).
//
// A DDS writer is named on the wire by its RTPS GUID (DDSI-RTPS 8.2.4): a 12-byte GUID prefix,
// shared by every entity of one participant, and a 4-byte entity id. Both vendors use the same
// GUIDs, so a Cyclone reader and a Fast DDS reader name one Fast DDS (or Cyclone) writer alike,
// and two writers belong to one participant exactly when their prefixes are equal:
//   Cyclone DDS  dds_sample_info_t.publication_handle -> dds_get_matched_publication_data().key;
//   Fast DDS     SampleInfo::sample_identity.writer_guid();
//   in-process   a prefix the adapter gives each bus (byte 0 is 0xff: no DDS vendor uses it).
// Control code sees only this opaque value; the adapters fill it (transport/detail/).
//
// What it is worth: without DDS Security, a GUID is what a participant says it is in its own
// discovery messages. It tells writers apart (a foreign process gets a new one; it cannot take an
// existing participant's prefix without also sending as it), which is what the roster needs, but
// it is not an authenticated identity (docs/security.md). With DDS Security the prefix is bound
// to the participant's certificate at authentication, and the same value becomes one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace farm::transport {

using ParticipantId = std::array<std::uint8_t, 12>;  // the RTPS GUID prefix

struct WriterId {
  ParticipantId participant{};           // all zero: unknown (never a valid prefix)
  std::array<std::uint8_t, 4> entity{};  // the writer's RTPS entity id
  bool known() const {
    for (auto b : participant)
      if (b != 0) return true;
    return false;
  }
  bool operator==(const WriterId&) const = default;
};

// Appends n bytes as lower-case hex, two digits each.
void append_hex(std::string& out, const std::uint8_t* bytes, std::size_t n);
// Lower-case hex, "0110a3f2.5e000000.01000000" (prefix in three words of four bytes).
std::string to_string(const ParticipantId& participant);
// The prefix as above, then ":" and the entity id in hex.
std::string to_string(const WriterId& writer);

// A received sample and its writer.
template <class T>
struct Received {
  WriterId writer;
  T sample;
};

}  // namespace farm::transport
