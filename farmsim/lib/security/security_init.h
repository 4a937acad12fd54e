#pragma once
// `farmsim security init DIR SCENARIO`: the certificates, keys and signed documents of a secured
// run (OMG DDS Security builtin plugins), laid out as transport/security/security_options.h says.
//
//  * Two CAs, EC prime256v1 keys, self-signed: the identity CA signs each participant's identity
//    certificates, the permissions CA signs the governance
//    and every permissions document (S/MIME, `openssl smime -sign -text`). Their private keys
//    are in DIR/ca-private/ (mode 0700, with a README: keep them offline); DIR/ca/ holds only the
//    CA certificates.
//  * One folder per participant, DIR/<participant>/ (mode 0700): key.pem (0600), two identity
//    certificates with that key, cert_cyclone.pem (subject CN=<participant>,OU=cyclone.<n>,
//    O=farmsim) and cert_fast.pem (OU=fast.<n>), whose <n> is the smallest that puts each in its
//    vendor's half of the GUIDs (transport/security/security_options.h: so that Cyclone begins
//    every mixed-vendor handshake; transport/security/identity.h: how every process knows each
//    role's GUID from that), and permissions.xml and permissions.p7s (one grant per identity).
//    Participants: plant, farm_controller, recorder (the conductor), agent_<id> for every
//    turbine of the scenario, observer_<k> for k = 1..observers.
//  * Governance (DIR/governance.xml, .p7s): unauthenticated participants refused, join access
//    control on, discovery and liveliness protected (ENCRYPT); every RTPS message protected as
//    a whole (rtps_protection_kind): ENCRYPT (AES-GCM) or SIGN (GMAC), which covers each of its
//    submessages, payloads included (the cheapest on both vendors). With mixed_vendors, for
//    farms of both Cyclone DDS and Fast DDS participants: every submessage protected instead
//    (metadata_protection_kind), since with RTPS protection their handshakes can fail
//    (docs/security.md, "Vendors"). Never a separate payload protection (Fast DDS 2.9.1 cannot
//    decode a signed payload).
//  * Permissions by role (topics farm/<Type>; P = partition farm.turbine.* , N =
//  farm.turbine.<id>):
//      plant           writes TurbineMeasurement, TurbineTrim (P), PlantTruth, PlantRecord; reads
//                      TurbineCommand, TurbineStatus (P)
//      agent_<id>      writes TurbineCommand, TurbineStatus (N); reads TurbineMeasurement,
//                      TurbineTrim, FarmReference (N)
//      farm_controller writes FarmReference (P), FarmStatus, StatusRecord; reads TurbineStatus (P)
//      recorder        writes Start; reads everything
//      observer_<k>    reads everything
//    and every participant but an observer writes Announce, ParticipantReport and Stop (a
//    participant that fails ends the run with a Stop naming why: docs/protocol.md, "Timeouts");
//    an observer writes Announce only (the conductor waits for its READY). Everyone reads Announce,
//    Start and Stop. Anything else is denied (<default>DENY</default>).
// Validity: every certificate and permissions grant from now for valid_days days.
//
// Errors: core::ConfigError (the scenario, an existing non-empty DIR, bad options, a failing
// openssl command with its output).
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/farm_scenario.h"

namespace farm::sim {

enum class PayloadProtection { kSign, kEncrypt };

struct SecurityInitOptions {
  std::filesystem::path dir;
  int observers = 0;     // 0..64
  int valid_days = 365;  // >= 1
  PayloadProtection protection = PayloadProtection::kEncrypt;
  // The farm has participants of both vendors (processes or observers): protection per
  // submessage rather than per RTPS message (above).
  bool mixed_vendors = false;
};

// The participants of a scenario's run, in the order their files are made.
std::vector<std::string> security_participants(const FarmScenario& scenario, int observers);

// Makes DIR and everything in it; returns the participants made.
std::vector<std::string> init_security(const FarmScenario& scenario,
                                       const SecurityInitOptions& options);

// The permissions document (XML) of one participant (exposed for tests that make a forged one).
std::string permissions_xml(const std::string& participant, const std::string& not_before,
                            const std::string& not_after);

// Runs `openssl ARGS...`; throws core::ConfigError with its output if it fails.
void run_openssl(const std::vector<std::string>& args);

}  // namespace farm::sim
