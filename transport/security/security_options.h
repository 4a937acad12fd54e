#pragma once
// SecurityOptions: the files of one participant of a secured run (OMG DDS Security 1.1, the
// builtin plugins: PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC
// cryptography), as `farmsim security init DIR` lays them out:
//   DIR/ca/identity_ca.pem       the CA that signs every identity certificate
//   DIR/ca/permissions_ca.pem    the CA that signs the governance and every permissions document
//   DIR/governance.p7s           the domain's governance (S/MIME, signed by the permissions CA)
//   DIR/<participant>/cert_cyclone.pem  this participant's identity certificate when it runs on
//                                Cyclone DDS (subject CN=<participant>,OU=cyclone.<n>,O=farmsim)
//   DIR/<participant>/cert_fast.pem     the same on Fast DDS (subject
//                                CN=<participant>,OU=fast.<n>,O=farmsim)
//   DIR/<participant>/key.pem    the private key of both (EC prime256v1, mode 0600)
//   DIR/<participant>/permissions.p7s  what it may publish and subscribe (signed; one grant per
//                                subject, with the same rules)
//
// Why two identities: under DDS Security a participant's GUID is derived from its certificate's
// subject (DDS Security 1.1 sec. 9.3.3: 1, then the first 47 bits of SHA-256 of the subject's
// DER), and of two participants the one with the smaller GUID begins the handshake. Fast DDS
// 2.9.1 begins with DH+MODP-2048-256 and a public key that Cyclone DDS 0.10 cannot decode; Cyclone
// begins with ECDH+prime256v1-CEUM, which both complete. `security init` picks each subject's
// <n> so that Cyclone identities fall in the lower half of the GUIDs (first hash bit 0) and Fast
// identities in the upper half, so that Cyclone begins every mixed pair.
// Participants: plant, farm_controller, recorder (the conductor), agent_<turbine id>,
// observer_<k>.
//
// A secured bus (BusOptions::security set) hands these files to its vendor's plugins
// (transport/security/vendor_security.h) and routes TurbineCommand and TurbineStatus per turbine
// as well (is_turbine_output), so that a participant's permissions can name the turbines it may
// write for (partition farm.turbine.<id>): per-turbine endpoints of a secured bus are in their
// turbine's partition only, never in the default one.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "idl/farm_messages.h"

namespace farm::transport {

struct SecurityOptions {
  std::string participant;  // the name of its folder: "plant", "agent_3", ... (for messages)
  std::filesystem::path identity_ca;
  std::filesystem::path identity_certificate_cyclone;
  std::filesystem::path identity_certificate_fast;
  std::filesystem::path private_key;
  std::filesystem::path permissions_ca;
  std::filesystem::path governance;
  std::filesystem::path permissions;
};

// The files of `participant` in a folder laid out as above (nothing is checked here).
SecurityOptions security_files(const std::filesystem::path& dir, const std::string& participant);

// The half of the GUID space that participants with this identity get: the first bit of the
// SHA-256 of the certificate's subject (DER), true for the upper half. Throws core::ConfigError
// for a file that is not a PEM certificate.
bool in_upper_guid_half(const std::filesystem::path& certificate);

// The participant name of a role's process: "plant", "farm_controller", "recorder",
// "agent_<turbine_id>", "observer_<turbine_id>".
std::string security_participant_name(Role role, std::uint16_t turbine_id);

// Checks the files before a participant is made, so that a bad file fails at start with its
// name instead of as a refused DDS participant: every file exists and is readable; the identity
// certificate is signed by the identity CA and valid now; the private key is the certificate's
// and is not readable by group or others; each certificate's GUID half is its vendor's (above); the
// governance and the permissions are S/MIME documents signed by the permissions CA. Throws
// core::ConfigError (file, the participant, what is wrong).
void check_security_files(const SecurityOptions& security);

// The governance's rtps_protection_kind as written (NONE, SIGN, ENCRYPT, ...), "NONE" where it has
// none. Throws core::ConfigError naming the file if it cannot be read.
std::string rtps_protection_kind(const std::filesystem::path& governance);

// For a farm with participants of both vendors: the governance must protect each submessage, not
// each RTPS message (rtps_protection_kind NONE), because with RTPS protection Cyclone 0.10 and
// Fast DDS 2.9.1 participants can fail to authenticate each other (docs/security.md, "Vendors";
// `farmsim security init --mixed-vendors` makes such a governance). Throws core::ConfigError
// naming the file, the key and the fix otherwise, or if the file cannot be read.
void check_governance_for_mixed_vendors(const std::filesystem::path& governance);

}  // namespace farm::transport
