#pragma once
// Whether a secure peer's participant name is the identity it authenticated
// with. In DDS-Security (PKI-DH) a participant's GUID prefix is bound to the
// subject name of its identity certificate: the handshake refuses a GUID
// whose first 47 bits after the top bit are not the SHA-256 of that subject
// (DER). The participant name, by contrast, is whatever the peer declares.
//
// The identities of a security folder share one subject form and differ in
// their CN, which is the node name (scripts/make-certs writes CN=NODE).
// PeerIdentity takes that form from this node's own certificate. vouches()
// is true iff the subject `declared_name` would have, CN=declared_name,
// yields exactly the peer's GUID prefix: a peer holding agent_1's identity
// that calls itself agent_2 is not vouched for.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "common/core/status.h"

namespace actformer::pubsub {

using GuidPrefixBytes = std::array<uint8_t, 12>;

class PeerIdentity {
 public:
  // Reads the subject form from this node's PEM certificate; an error names
  // the file, or says the certificate is expired or not yet valid, or that
  // its subject has no CN.
  static Result<PeerIdentity> from_certificate(const std::string& pem_path);

  bool vouches(const std::string& declared_name, const GuidPrefixBytes& prefix) const;

  // The first 6 GUID prefix bytes of the identity CN=name (top bit set).
  std::array<uint8_t, 6> prefix_of(const std::string& name) const;

 private:
  struct Form;
  explicit PeerIdentity(std::shared_ptr<const Form> form) : form_(std::move(form)) {}
  std::shared_ptr<const Form> form_;
};

}  // namespace actformer::pubsub
