#pragma once
// The security settings of each vendor's participant, from SecurityOptions (security_options.h).
// Both load the OMG builtin plugins: PKI-DH (authentication), Access-Permissions (access
// control), AES-GCM-GMAC (cryptography); every file is passed as a "file:" URI.
//  * Cyclone DDS 0.10: participant QoS properties dds.sec.auth.*, dds.sec.access.*,
//    dds.sec.crypto.* (library path, init and finalize function of each plugin, then the files).
//    The plugins are the shared libraries found at build time (FARM_CYCLONE_SECURITY_DIR).
//  * Fast DDS 2.9: the participant's PropertyPolicy: dds.sec.auth.plugin = builtin.PKI-DH,
//    dds.sec.auth.builtin.PKI-DH.{identity_ca, identity_certificate, private_key},
//    dds.sec.access.plugin = builtin.Access-Permissions,
//    dds.sec.access.builtin.Access-Permissions.{permissions_ca, governance, permissions},
//    dds.sec.crypto.plugin = builtin.AES-GCM-GMAC.
#include <string>
#include <utility>
#include <vector>

#include "transport/security/security_options.h"

namespace farm::transport::detail {

using Properties = std::vector<std::pair<std::string, std::string>>;

Properties cyclone_security_properties(const SecurityOptions& security);
Properties fast_security_properties(const SecurityOptions& security);

// The partitions of a per-turbine endpoint's writer (reader) for `turbine_id` on a bus with
// turbines: {"", farm.turbine.<id>} ({farm.turbine.<id>}); secured: {farm.turbine.<id>} for
// both, so that permissions name the turbines a participant writes for (security_options.h).
std::vector<std::string> turbine_writer_partitions(bool secured, std::uint16_t turbine_id);

}  // namespace farm::transport::detail
