#pragma once
// The identity of a farmsim participant under DDS Security, and the GUID it gives.
//
// `farmsim security init` gives participant P ("plant", "agent_3", ...) one identity certificate
// per vendor, subject O=farmsim, OU=<vendor>.<n>, CN=P (in that order; each a UTF8String), where
// <n> is the smallest nonce that puts the subject's hash in the vendor's half of the GUIDs (first
// hash bit 0 for Cyclone DDS, 1 for Fast DDS: security_options.h says why).
//
// Both vendors derive the first six bytes of a secured participant's GUID prefix from the
// subject of its identity certificate (DDS Security 1.1 sec. 9.3.3):
//   bit 0 = 1,  bits 1..47 = bits 0..46 of SHA-256(DER of the subject),
// and the authentication handshake refuses a remote participant whose GUID does not derive from
// the certificate it presents. So in a secured run the GUID prefix of a writer says which
// identity the identity CA gave it, and the roster takes a role only from the identity that
// names it (lockstep/roster.h).
#include <openssl/types.h>

#include <array>
#include <cstdint>
#include <string>

#include "transport/bus.h"
#include "transport/writer_id.h"

namespace farm::transport {

// Nonces tried for a subject (each fits with probability 1/2).
inline constexpr int kIdentityNonces = 256;

// The nonce <n> of participant's identity for `vendor` (kCyclone or kFast). Throws
// std::invalid_argument for another vendor and std::runtime_error if no nonce fits.
int identity_nonce(const std::string& participant, Vendor vendor);

// Its subject as `openssl req -subj` takes it ("/O=farmsim/OU=fast.1/CN=plant") and in RFC 2253,
// as a permissions document's <subject_name> holds it ("CN=plant,OU=fast.1,O=farmsim").
std::string identity_subject_arg(const std::string& participant, Vendor vendor, int nonce);
std::string identity_subject_rfc2253(const std::string& participant, Vendor vendor, int nonce);

// The first six bytes of the GUID prefix of a secured participant with that identity.
using GuidPrefixHead = std::array<std::uint8_t, 6>;
GuidPrefixHead identity_guid_head(const std::string& participant, Vendor vendor);

// SHA-256 of a subject name's DER, the hash both vendors derive the GUID from. Throws
// std::runtime_error if OpenSSL cannot compute it.
using SubjectHash = std::array<unsigned char, 32>;
SubjectHash subject_hash(const X509_NAME* subject);

// The GUID head a subject of that hash gives; `in_upper_guid_half(hash)`: whether it lies in
// Fast DDS's half of the GUIDs (security_options.h).
GuidPrefixHead guid_head_of_subject_hash(const SubjectHash& hash);
inline bool in_upper_guid_half(const SubjectHash& hash) {
  return (hash[0] & 0x80) != 0;
}

// The heads of participant's two identities: Cyclone DDS's, then Fast DDS's.
using IdentityGuidHeads = std::array<GuidPrefixHead, 2>;
IdentityGuidHeads identity_guid_heads(const std::string& participant);

// Whether `guid` is that of a secured participant with one of these identities.
bool guid_names_identity(const ParticipantId& guid, const IdentityGuidHeads& heads);
inline bool guid_names_identity(const ParticipantId& guid, const std::string& participant) {
  return guid_names_identity(guid, identity_guid_heads(participant));
}

}  // namespace farm::transport
