#include "transport/security/identity.h"

#include <openssl/evp.h>
#include <openssl/x509.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <utility>

namespace farm::transport {
namespace {

using NamePtr = std::unique_ptr<X509_NAME, decltype(&X509_NAME_free)>;

std::string vendor_text(Vendor vendor) {
  if (vendor != Vendor::kCyclone && vendor != Vendor::kFast)
    throw std::invalid_argument("an identity is of Cyclone DDS or Fast DDS, not " +
                                std::string(to_string(vendor)));
  return std::string(to_string(vendor));
}

// The hash of the subject as `openssl req -subj` builds it: the entries in order, MBSTRING_ASC
// under OpenSSL's default string mask (UTF8String).
SubjectHash subject_hash_of(const std::string& participant, const std::string& vendor, int nonce) {
  NamePtr name(X509_NAME_new(), &X509_NAME_free);
  const std::string unit = vendor + "." + std::to_string(nonce);
  const auto add = [&](const char* field, const std::string& value) {
    if (!name || X509_NAME_add_entry_by_txt(name.get(), field, MBSTRING_ASC,
                                            reinterpret_cast<const unsigned char*>(value.c_str()),
                                            -1, -1, 0) != 1)
      throw std::runtime_error("OpenSSL cannot make the subject of identity " + participant);
  };
  add("O", "farmsim");
  add("OU", unit);
  add("CN", participant);
  return subject_hash(name.get());
}

// The smallest nonce whose subject lands in the vendor's half, and that subject's hash.
std::pair<int, SubjectHash> fitting_subject(const std::string& participant, Vendor vendor) {
  const std::string v = vendor_text(vendor);
  const bool upper = vendor == Vendor::kFast;
  for (int nonce = 0; nonce < kIdentityNonces; ++nonce) {
    const SubjectHash hash = subject_hash_of(participant, v, nonce);
    if (in_upper_guid_half(hash) == upper) return {nonce, hash};
  }
  throw std::runtime_error("no subject of identity " + participant + " in the " + v +
                           " half of the GUIDs in " + std::to_string(kIdentityNonces) + " tries");
}

}  // namespace

SubjectHash subject_hash(const X509_NAME* subject) {
  SubjectHash hash{};
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (X509_NAME_digest(subject, EVP_sha256(), md, &length) != 1 || length != hash.size())
    throw std::runtime_error("OpenSSL cannot hash a subject name");
  std::copy(md, md + hash.size(), hash.begin());
  return hash;
}

int identity_nonce(const std::string& participant, Vendor vendor) {
  return fitting_subject(participant, vendor).first;
}

std::string identity_subject_arg(const std::string& participant, Vendor vendor, int nonce) {
  return "/O=farmsim/OU=" + vendor_text(vendor) + "." + std::to_string(nonce) +
         "/CN=" + participant;
}

std::string identity_subject_rfc2253(const std::string& participant, Vendor vendor, int nonce) {
  return "CN=" + participant + ",OU=" + vendor_text(vendor) + "." + std::to_string(nonce) +
         ",O=farmsim";
}

GuidPrefixHead identity_guid_head(const std::string& participant, Vendor vendor) {
  return guid_head_of_subject_hash(fitting_subject(participant, vendor).second);
}

GuidPrefixHead guid_head_of_subject_hash(const SubjectHash& md) {
  GuidPrefixHead head{};
  head[0] = static_cast<std::uint8_t>(0x80 | (md[0] >> 1));
  for (std::size_t i = 1; i < head.size(); ++i)
    head[i] = static_cast<std::uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return head;
}

IdentityGuidHeads identity_guid_heads(const std::string& participant) {
  return {identity_guid_head(participant, Vendor::kCyclone),
          identity_guid_head(participant, Vendor::kFast)};
}

bool guid_names_identity(const ParticipantId& guid, const IdentityGuidHeads& heads) {
  for (const auto& head : heads)
    if (std::equal(head.begin(), head.end(), guid.begin())) return true;
  return false;
}

}  // namespace farm::transport
