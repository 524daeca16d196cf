// PeerIdentity against an independent oracle: the GUID prefix DDS-Security
// binds to an identity is the SHA-256 of its certificate's subject (DER);
// here the openssl command line cuts that subject out of each node's real
// certificate (asn1parse) and hashes it (dgst), and PeerIdentity, which
// rebuilds the subject from its own node's certificate with another CN,
// must agree for every node of the folder. Then what vouches() accepts and
// what from_certificate() refuses.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/pubsub/dds/peer_identity.h"
#include "tests/support/make_certs.h"

namespace actformer::pubsub {
namespace {

std::string run(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    pclose(pipe);
  }
  return out;
}

// SHA-256 of the subject of `pem` whose CN is `name`, by the openssl CLI (hex).
std::string subject_sha256(const std::string& pem, const std::string& name) {
  const std::string script = pem + ".subject.sh";
  std::ofstream(script) << "set -e\n"
                        << "line=$(openssl asn1parse -in \"$1\" | awk -v cn=\":$2\" '/d=2/ {o=$0} index($0, cn) {print o; exit}')\n"
                        << "off=$(sed -E 's/^ *([0-9]+):.*/\\1/' <<<\"$line\")\n"
                        << "hl=$(sed -E 's/.*hl= *([0-9]+).*/\\1/' <<<\"$line\")\n"
                        << "l=$(sed -E 's/.* l= *([0-9]+).*/\\1/' <<<\"$line\")\n"
                        << "openssl asn1parse -in \"$1\" -offset \"$off\" -length $((hl + l)) -out \"$1.subject.der\" -noout\n"
                        << "openssl dgst -sha256 -binary \"$1.subject.der\" | od -An -v -tx1 | tr -d ' \\n'\n";
  return run("bash " + script + " " + pem + " " + name);
}

// The first 6 prefix bytes DDS-Security derives from a subject hash: the top
// bit set, then the hash's first 47 bits.
std::array<uint8_t, 6> prefix_from_hash(const std::string& hex) {
  std::array<uint8_t, 6> md{}, prefix{};
  for (int i = 0; i < 6; ++i) md[i] = static_cast<uint8_t>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  prefix[0] = static_cast<uint8_t>(0x80 | (md[0] >> 1));
  for (int i = 1; i < 6; ++i) prefix[i] = static_cast<uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return prefix;
}

GuidPrefixBytes full_prefix(const std::array<uint8_t, 6>& head) {
  GuidPrefixBytes prefix{};
  std::copy(head.begin(), head.end(), prefix.begin());
  prefix[11] = 0x42;  // the rest is the participant's own
  return prefix;
}

// A security folder of this test process's own (ctest runs the cases in
// parallel processes), made once per process.
class PeerIdentityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (dir_.empty()) {
      dir_ = ::testing::TempDir() + "/peer_identity_certs_" + std::to_string(getpid());
      made_ = testing::make_certs(dir_, "--agents 2");
    }
    ASSERT_TRUE(made_) << "scripts/make-certs failed: see " << dir_ << ".log";
  }
  static std::string dir_;
  static bool made_;
};
std::string PeerIdentityTest::dir_;
bool PeerIdentityTest::made_ = false;

TEST_F(PeerIdentityTest, PrefixesEqualTheHashOfEachRealCertificatesSubject) {
  auto identity = PeerIdentity::from_certificate(dir_ + "/agent_1.pem");
  ASSERT_TRUE(identity.is_ok()) << identity.status().message();
  for (const std::string name : {"agent_1", "agent_2", "ego_0", "world", "conductor"}) {
    const std::string hash = subject_sha256(dir_ + "/" + name + ".pem", name);
    ASSERT_EQ(hash.size(), 64u) << name << ": openssl gave '" << hash << "'";
    EXPECT_EQ(identity->prefix_of(name), prefix_from_hash(hash)) << name;
  }
}

TEST_F(PeerIdentityTest, VouchesOnlyForTheNameTheIdentityCarries) {
  auto identity = PeerIdentity::from_certificate(dir_ + "/ego_0.pem");
  ASSERT_TRUE(identity.is_ok());
  const GuidPrefixBytes agent_1 = full_prefix(identity->prefix_of("agent_1"));
  EXPECT_TRUE(identity->vouches("agent_1", agent_1));
  EXPECT_FALSE(identity->vouches("agent_2", agent_1));  // agent_1's identity calling itself agent_2
  EXPECT_FALSE(identity->vouches("", agent_1));
  GuidPrefixBytes flipped = agent_1;
  flipped[5] ^= 0x01;  // one bit of the 47 off
  EXPECT_FALSE(identity->vouches("agent_1", flipped));
  EXPECT_NE(identity->prefix_of("agent_1"), identity->prefix_of("agent_10"));
}

TEST_F(PeerIdentityTest, RefusesMissingAndUnusableCertificates) {
  auto missing = PeerIdentity::from_certificate(dir_ + "/nobody.pem");
  ASSERT_FALSE(missing.is_ok());
  EXPECT_NE(missing.status().message().find("nobody.pem"), std::string::npos) << missing.status().message();
  const std::string garbage = dir_ + "/garbage.pem";
  std::ofstream(garbage) << "-----BEGIN CERTIFICATE-----\nnot a certificate\n-----END CERTIFICATE-----\n";
  EXPECT_FALSE(PeerIdentity::from_certificate(garbage).is_ok());
  const std::string no_cn = dir_ + "/no_cn.pem";
  run("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " + dir_ +
      "/no_cn.key -subj /O=ActFormer -days 1 -out " + no_cn + " 2>/dev/null");
  ASSERT_TRUE(std::filesystem::exists(no_cn));
  auto without = PeerIdentity::from_certificate(no_cn);
  ASSERT_FALSE(without.is_ok());
  EXPECT_NE(without.status().message().find("no CN"), std::string::npos) << without.status().message();
}

}  // namespace
}  // namespace actformer::pubsub
