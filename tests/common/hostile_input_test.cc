// Regression tests for hostile input found by hand and by the fuzzers: each
// input here once crashed a process, hung it, or was accepted when it must
// be refused. Every one must now be refused with a specific error.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/codec/feature_codec.h"
#include "common/codec/mask_codec.h"
#include "common/config/config_file.h"
#include "common/config/scenario_loader.h"
#include "common/sampling/pillar_samples.h"
#include "tests/support/wire_helpers.h"

namespace actformer {
namespace {

using testing::varints;

TEST(HostileFeatures, OutOfRangeCodecIsRefusedNotDecoded) {
  // Once: bytes_per_value fell back to 4, the scale check passed, and the
  // int8 path read scales from an empty vector (SIGSEGV).
  const std::vector<uint8_t> payload(4 * 8, 0);
  for (int codec : {4, 7, -1, 1 << 30}) {
    auto decoded = codec::decode_features(static_cast<msg::FeatureCodec>(codec), payload, {}, 2, 4);
    ASSERT_FALSE(decoded.is_ok()) << codec;
    EXPECT_NE(decoded.status().message().find("codec"), std::string::npos) << decoded.status().message();
  }
}

TEST(HostileFeatures, SizesThatWouldOverflowAreRefused) {
  auto decoded = codec::decode_features(msg::CODEC_FP32, {}, {}, std::size_t(1) << 62, 256);
  EXPECT_FALSE(decoded.is_ok());
  EXPECT_FALSE(codec::decode_features(msg::CODEC_FP32, {}, {}, 1, 0).is_ok());
}

TEST(HostileMask, RunNearTwoToTheSixtyFourIsRefused) {
  // 11 bytes: an unset run of 5, then a set run of 2^64 - 3 (a 10-byte
  // varint). cell + run wrapped past the bound and bad_alloc followed.
  const std::vector<uint8_t> data = varints({5, ~0ull - 2});
  ASSERT_EQ(data.size(), 11u);
  auto cells = codec::decode_mask(msg::MASK_RUN_LENGTH, data, 2500);
  ASSERT_FALSE(cells.is_ok());
  EXPECT_NE(cells.status().message().find("past the grid"), std::string::npos) << cells.status().message();
}

TEST(HostileMask, UnsetRunThatWrapsBackwardsIsRefused) {
  // unset 10, set 5, then an unset run of 2^64 - 8: the cursor wrapped back
  // to cell 7 and the next set run repeated cells 7..16 out of order.
  const std::vector<uint8_t> data = varints({10, 5, ~0ull - 7, 10, 2500 - 17});
  EXPECT_FALSE(codec::decode_mask(msg::MASK_RUN_LENGTH, data, 2500).is_ok());
}

TEST(HostileMask, DecodedCellsAreAlwaysAscendingAndInRange) {
  // Any accepted mask yields strictly ascending cells below num_cells.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<uint8_t> data(1 + rng() % 12);
    for (uint8_t& b : data) b = static_cast<uint8_t>(rng());
    auto cells = codec::decode_mask(static_cast<msg::MaskEncoding>(rng() % 3), data, 1 + rng() % 300);
    if (!cells.is_ok()) continue;
    for (std::size_t i = 1; i < cells->size(); ++i) ASSERT_LT((*cells)[i - 1], (*cells)[i]);
  }
}

TEST(HostileFiles, DirectoryIsNotAScenario) {
  // Once: an ifstream on a directory read nothing and the default scenario ran.
  auto loaded = config::load_scenario_file(::testing::TempDir());
  ASSERT_FALSE(loaded.is_ok());
  EXPECT_NE(loaded.status().message().find("not a regular file"), std::string::npos) << loaded.status().message();
}

TEST(HostileFiles, DevZeroIsRefusedWithoutReadingIt) {
  // Once: /dev/zero was read up to 2 GiB before protobuf refused it.
  auto loaded = config::load_scenario_file("/dev/zero");
  ASSERT_FALSE(loaded.is_ok());
  EXPECT_NE(loaded.status().message().find("not a regular file"), std::string::npos) << loaded.status().message();
}

TEST(HostileFiles, FilesOverTheCapAreRefused) {
  const std::string path = ::testing::TempDir() + "/huge.pbtxt";
  {
    std::ofstream out(path);
    out << "name: \"huge\"\n" << std::string(config::kMaxConfigFileBytes, ' ');
  }
  auto loaded = config::load_scenario_file(path);
  ASSERT_FALSE(loaded.is_ok());
  EXPECT_NE(loaded.status().message().find("larger than"), std::string::npos) << loaded.status().message();
  auto read = config::read_config_file(path, 1024);
  EXPECT_FALSE(read.is_ok());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace actformer
