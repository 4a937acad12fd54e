#include "transport/security/security_options.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/config/config_error.h"
#include "transport/bus.h"
#include "transport/security/identity.h"

namespace farm::transport {
namespace {

namespace fs = std::filesystem;

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const SecurityOptions& s, const fs::path& file, const std::string& what) {
  throw core::ConfigError(file.string(), "security participant '" + s.participant + "'", what);
}

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

BioPtr open_file(const SecurityOptions& s, const fs::path& file, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    fail(s, file, std::string("no ") + what + " here (run `farmsim security init`)");
  BioPtr bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(s, file, std::string("cannot read the ") + what);
  return bio;
}

X509Ptr read_certificate(const SecurityOptions& s, const fs::path& file, const char* what) {
  BioPtr bio = open_file(s, file, what);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(s, file, std::string("not a PEM certificate (") + what + "): " + openssl_error());
  return cert;
}

StorePtr store_of(const SecurityOptions& s, const fs::path& ca_file, const char* what) {
  X509Ptr ca = read_certificate(s, ca_file, what);
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1)
    fail(s, ca_file, "cannot use the CA certificate: " + openssl_error());
  return store;
}

// An S/MIME document signed by the CA of `store` (the signer's certificate is in the document).
void check_signed(const SecurityOptions& s, const fs::path& file, const char* what,
                  X509_STORE* store, const fs::path& ca_file) {
  BioPtr bio = open_file(s, file, what);
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(bio.get(), &content));
  BioPtr content_owner(content);
  if (!p7) fail(s, file, std::string("not an S/MIME signed ") + what + ": " + openssl_error());
  BioPtr out(BIO_new(BIO_s_mem()));
  // PKCS7_TEXT: `openssl smime -sign -text` prefixed the content with a text/plain header.
  if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1) {
    fail(s, file,
         std::string("the ") + what + " is not signed by the permissions CA " + ca_file.string() +
             " (" + openssl_error() + ")");
  }
}

bool upper_half(const X509* cert) {
  return in_upper_guid_half(subject_hash(X509_get_subject_name(cert)));
}

// Whether the certificate's subject gives the GUID of `head` (identity.h).
bool gives_guid_head(const X509* cert, const GuidPrefixHead& head) {
  return guid_head_of_subject_hash(subject_hash(X509_get_subject_name(cert))) == head;
}

std::string subject_of(const X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

}  // namespace

bool in_upper_guid_half(const fs::path& certificate) {
  SecurityOptions s;
  s.participant = certificate.parent_path().filename().string();
  return upper_half(read_certificate(s, certificate, "identity certificate").get());
}

SecurityOptions security_files(const fs::path& dir, const std::string& participant) {
  SecurityOptions s;
  s.participant = participant;
  s.identity_ca = dir / "ca" / "identity_ca.pem";
  s.permissions_ca = dir / "ca" / "permissions_ca.pem";
  s.governance = dir / "governance.p7s";
  s.identity_certificate_cyclone = dir / participant / "cert_cyclone.pem";
  s.identity_certificate_fast = dir / participant / "cert_fast.pem";
  s.private_key = dir / participant / "key.pem";
  s.permissions = dir / participant / "permissions.p7s";
  return s;
}

std::string security_participant_name(Role role, std::uint16_t turbine_id) {
  switch (role) {
    case Role::kPlant:
      return "plant";
    case Role::kFarmController:
      return "farm_controller";
    case Role::kRecorder:
      return "recorder";
    case Role::kAgent:
      return "agent_" + std::to_string(turbine_id);
    case Role::kObserver:
      return "observer_" + std::to_string(turbine_id);
  }
  return "role_" + std::to_string(static_cast<int>(role));
}

void check_security_files(const SecurityOptions& s) {
  ERR_clear_error();
  const StorePtr identity_store = store_of(s, s.identity_ca, "identity CA certificate");
  BioPtr key_bio = open_file(s, s.private_key, "private key");
  KeyPtr key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(s, s.private_key, "not a PEM private key: " + openssl_error());
  struct stat st {};
  if (::stat(s.private_key.c_str(), &st) == 0 && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0)
    fail(s, s.private_key, "the private key is readable by others (expected mode 0600)");
  // Each identity: signed by the identity CA, valid now, the private key's, in its vendor's
  // half of the GUIDs, and the participant's (identity.h: the rosters of the others take a
  // role only from its identity).
  for (const bool fast : {false, true}) {
    const fs::path& file = fast ? s.identity_certificate_fast : s.identity_certificate_cyclone;
    const X509Ptr cert = read_certificate(s, file, "identity certificate");
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), identity_store.get(), cert.get(), nullptr) != 1)
      fail(s, file, "cannot verify the certificate: " + openssl_error());
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      fail(s, file,
           std::string("the identity certificate does not verify against the identity CA ") +
               s.identity_ca.string() + ": " + X509_verify_cert_error_string(err));
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      fail(s, s.private_key, "the private key is not the one of " + file.string());
    if (upper_half(cert.get()) != fast)
      fail(s, file,
           std::string("its subject puts the participant in the ") + (fast ? "lower" : "upper") +
               " half of the GUIDs, where a " + (fast ? "Fast DDS" : "Cyclone DDS") +
               " identity may not be (mixed-vendor handshakes would fail; make the files anew "
               "with `farmsim security init`)");
    const Vendor vendor = fast ? Vendor::kFast : Vendor::kCyclone;
    if (!gives_guid_head(cert.get(), identity_guid_head(s.participant, vendor)))
      fail(s, file,
           "its subject " + subject_of(cert.get()) + " is not the identity of '" + s.participant +
               "' (" +
               identity_subject_rfc2253(s.participant, vendor,
                                        identity_nonce(s.participant, vendor)) +
               "): every other participant would refuse it its role");
  }
  // Governance and permissions: signed by the permissions CA.
  const StorePtr permissions_store = store_of(s, s.permissions_ca, "permissions CA certificate");
  check_signed(s, s.governance, "governance document", permissions_store.get(), s.permissions_ca);
  check_signed(s, s.permissions, "permissions document", permissions_store.get(), s.permissions_ca);
}

std::string rtps_protection_kind(const fs::path& governance) {
  std::ifstream in(governance);
  if (!in) throw core::ConfigError(governance.string(), "file", "a readable governance document");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open = "<rtps_protection_kind>", close = "</rtps_protection_kind>";
  const auto begin = text.find(open);
  const auto end = begin == std::string::npos ? begin : text.find(close, begin);
  if (begin == std::string::npos || end == std::string::npos) return "NONE";  // the default
  std::string kind = text.substr(begin + open.size(), end - begin - open.size());
  kind.erase(0, kind.find_first_not_of(" \t\r\n"));
  kind.erase(kind.find_last_not_of(" \t\r\n") + 1);
  return kind;
}

void check_governance_for_mixed_vendors(const fs::path& governance) {
  const std::string kind = rtps_protection_kind(governance);
  if (kind == "NONE") return;
  throw core::ConfigError(
      governance.string(), "rtps_protection_kind",
      "NONE for a farm of both Cyclone DDS and Fast DDS participants, got " + kind +
          " (with RTPS protection their handshakes can fail and the run never starts; make the "
          "folder with `farmsim security init --mixed-vendors`)");
}

}  // namespace farm::transport
