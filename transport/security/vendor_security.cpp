#include "transport/security/vendor_security.h"

#include "transport/bus.h"

namespace farm::transport::detail {
namespace {

// Cyclone takes "file:" + path; Fast DDS only "file://" + path.
std::string uri(const std::filesystem::path& file) {
  return "file:" + std::filesystem::absolute(file).string();
}
std::string fast_uri(const std::filesystem::path& file) {
  return "file://" + std::filesystem::absolute(file).string();
}

std::string cyclone_plugin(const char* name) {
  return std::string(FARM_CYCLONE_SECURITY_DIR) + "/lib" + name + ".so";
}

}  // namespace

Properties cyclone_security_properties(const SecurityOptions& s) {
  return {
      {"dds.sec.auth.library.path", cyclone_plugin("dds_security_auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.auth.identity_ca", uri(s.identity_ca)},
      {"dds.sec.auth.identity_certificate", uri(s.identity_certificate_cyclone)},
      {"dds.sec.auth.private_key", uri(s.private_key)},
      {"dds.sec.access.library.path", cyclone_plugin("dds_security_ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.access.permissions_ca", uri(s.permissions_ca)},
      {"dds.sec.access.governance", uri(s.governance)},
      {"dds.sec.access.permissions", uri(s.permissions)},
      {"dds.sec.crypto.library.path", cyclone_plugin("dds_security_crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
}

Properties fast_security_properties(const SecurityOptions& s) {
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", fast_uri(s.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", fast_uri(s.identity_certificate_fast)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", fast_uri(s.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", fast_uri(s.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", fast_uri(s.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", fast_uri(s.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

std::vector<std::string> turbine_writer_partitions(bool secured, std::uint16_t turbine_id) {
  if (secured) return {turbine_partition(turbine_id)};
  return {"", turbine_partition(turbine_id)};
}

}  // namespace farm::transport::detail
