#include "common/pubsub/dds/peer_identity.h"

#include <algorithm>
#include <cstdio>

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/objects.h>
#include <openssl/pem.h>
#include <openssl/sha.h>
#include <openssl/x509.h>

namespace actformer::pubsub {

// The subject of this node's certificate; its CN is replaced per peer.
namespace {

std::string printed(const ASN1_TIME* time) {
  BIO* out = BIO_new(BIO_s_mem());
  ASN1_TIME_print(out, time);
  char* data = nullptr;
  const long length = BIO_get_mem_data(out, &data);
  std::string text(data, static_cast<std::size_t>(length));
  BIO_free(out);
  return text;
}

// Empty while `cert` is valid now; else why not.
std::string validity_problem(const X509* cert) {
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) < 0) return "expired on " + printed(X509_get0_notAfter(cert));
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) > 0) return "is not valid before " + printed(X509_get0_notBefore(cert));
  return "";
}

}  // namespace

struct PeerIdentity::Form {
  X509_NAME* subject = nullptr;
  int cn_index = -1;
  int cn_type = 0;  // the ASN.1 string type of the CN, kept so the DER matches
  ~Form() { X509_NAME_free(subject); }
};

Result<PeerIdentity> PeerIdentity::from_certificate(const std::string& pem_path) {
  FILE* file = std::fopen(pem_path.c_str(), "r");
  if (file == nullptr) return Status::io("cannot read the certificate " + pem_path);
  X509* cert = PEM_read_X509(file, nullptr, nullptr, nullptr);
  std::fclose(file);
  if (cert == nullptr) return Status::invalid_argument(pem_path + " is not a PEM certificate");
  if (const std::string problem = validity_problem(cert); !problem.empty()) {
    X509_free(cert);
    return Status::invalid_argument("DDS-Security: the certificate " + pem_path + " " + problem);
  }
  auto form = std::make_shared<Form>();
  form->subject = X509_NAME_dup(X509_get_subject_name(cert));
  X509_free(cert);
  form->cn_index = form->subject ? X509_NAME_get_index_by_NID(form->subject, NID_commonName, -1) : -1;
  if (form->cn_index < 0) return Status::invalid_argument(pem_path + ": the subject has no CN (the node name)");
  form->cn_type = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(form->subject, form->cn_index))->type;
  return PeerIdentity(std::move(form));
}

std::array<uint8_t, 6> PeerIdentity::prefix_of(const std::string& name) const {
  std::array<uint8_t, 6> prefix{};
  // A new CN entry in the old one's place: editing an entry in place would
  // leave the name's cached DER, and so its digest, unchanged.
  X509_NAME* subject = X509_NAME_dup(form_->subject);
  X509_NAME_ENTRY_free(X509_NAME_delete_entry(subject, form_->cn_index));
  const auto* bytes = reinterpret_cast<const unsigned char*>(name.data());
  X509_NAME_ENTRY* cn = X509_NAME_ENTRY_create_by_NID(nullptr, NID_commonName, form_->cn_type, bytes, static_cast<int>(name.size()));
  const bool renamed = cn != nullptr && X509_NAME_add_entry(subject, cn, form_->cn_index, 0) == 1;
  X509_NAME_ENTRY_free(cn);
  unsigned char md[SHA256_DIGEST_LENGTH];
  unsigned int length = 0;
  if (renamed && X509_NAME_digest(subject, EVP_sha256(), md, &length) == 1 && length == SHA256_DIGEST_LENGTH) {
    // The DDS-Security rule: bit 47 set, then the digest's first 47 bits.
    prefix[0] = static_cast<uint8_t>(0x80 | (md[0] >> 1));
    for (int i = 1; i < 6; ++i) prefix[i] = static_cast<uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  }
  X509_NAME_free(subject);
  return prefix;
}

bool PeerIdentity::vouches(const std::string& declared_name, const GuidPrefixBytes& prefix) const {
  if (declared_name.empty()) return false;
  const std::array<uint8_t, 6> expected = prefix_of(declared_name);
  return std::equal(expected.begin(), expected.end(), prefix.begin()) && (expected[0] & 0x80) != 0;
}

}  // namespace actformer::pubsub
