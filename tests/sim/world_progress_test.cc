// Where a world starts: a fresh run without a progress file, the saved run
// (its id, its next frame) with one, an explicit --start-frame over the
// saved frame, and a malformed file refused by name.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim_harness/world_server/world_progress.h"

namespace actformer::sim {
namespace {

std::string fresh_path(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/world_progress_" + name;
  std::filesystem::remove(path);
  return path;
}

TEST(WorldProgress, NoFileIsAFreshRun) {
  auto start = world_start(fresh_path("none"), std::nullopt, 77);
  ASSERT_TRUE(start.is_ok());
  EXPECT_EQ(start->run_id, 77u);
  EXPECT_EQ(start->next_frame, 0u);
  auto explicit_start = world_start("", 9, 78);
  ASSERT_TRUE(explicit_start.is_ok());
  EXPECT_EQ(explicit_start->next_frame, 9u);
}

TEST(WorldProgress, ASavedRunIsResumed) {
  const std::string path = fresh_path("saved");
  ASSERT_TRUE(write_world_progress(path, {0xabcdef, 6}).is_ok());
  auto start = world_start(path, std::nullopt, 1);
  ASSERT_TRUE(start.is_ok());
  EXPECT_EQ(start->run_id, 0xabcdefu);
  EXPECT_EQ(start->next_frame, 6u);
  auto told = world_start(path, 3, 1);
  ASSERT_TRUE(told.is_ok());
  EXPECT_EQ(told->run_id, 0xabcdefu);
  EXPECT_EQ(told->next_frame, 3u);
}

TEST(WorldProgress, AMalformedFileIsRefusedByName) {
  for (const char* text : {"", "run_id 5\n", "run_id x\nnext_frame 2\n", "next_frame 2\nrun_id 5\n", "run_id 5\nnext_frame 2\nmore\n"}) {
    const std::string path = fresh_path("bad");
    std::ofstream(path) << text;
    auto start = world_start(path, std::nullopt, 1);
    ASSERT_FALSE(start.is_ok()) << "'" << text << "'";
    EXPECT_NE(start.status().message().find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace actformer::sim
