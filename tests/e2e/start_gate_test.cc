// The world's start gate over real Fast DDS: frame 0 goes out only once
// every path a frame uses is matched, not just the world's own. Here the ego
// cannot hear agent_2 for its first seconds (transport faults aimed at
// agent_2's datagrams, its discovery included), while the world and
// agent_1 hear everyone at once: the slow discovery between two vehicles
// that containers show. Every frame, frame 0 included, must have agent_2's
// pose.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

constexpr int kFrames = 4;

TEST(StartGate, FrameZeroWaitsUntilTheEgoHearsEveryPartner) {
  const std::string out = ::testing::TempDir() + "/start_gate";
  std::filesystem::remove_all(out);
  auto launcher = process::ChildProcess::spawn(
      {ACTFORMER_LAUNCH, "--scenario", std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt", "--cars", "3",
       "--frames", std::to_string(kFrames), "--modes", "all_hit", "--transport", "udp", "--domain", "117", "--out", out,
       "--faults", "from=agent_2,partition_at_s=0,partition_s=5,peer=ego_0"},
      out + ".log");
  ASSERT_TRUE(launcher.is_ok());
  const auto code = launcher->wait_for(std::chrono::seconds(180));
  const std::string dir = out + "/3cars_all_hit";
  std::string logs = testing::tail(out + ".log", 10);
  for (const char* child : {"world", "ego", "agent_2"}) logs += testing::tail(dir + "/" + child + ".log", 10);
  ASSERT_EQ(code, 0) << logs;
  // The fault must have bitten: the ego did not hear agent_2 at first.
  std::smatch swallowed;
  const std::string ego_log = testing::slurp(dir + "/ego.log");
  ASSERT_TRUE(std::regex_search(ego_log, swallowed, std::regex("partition swallowed ([0-9]+) in"))) << logs;
  EXPECT_GT(std::stoull(swallowed[1]), 0u) << logs;
  auto records = config::read_records(dir + "/records.pb");
  ASSERT_TRUE(records.is_ok()) << records.status().message();
  ASSERT_EQ(records->size(), static_cast<std::size_t>(kFrames)) << logs;
  for (const config::FrameRecord& record : *records) {
    ASSERT_EQ(record.partners_size(), 2) << "frame " << record.frame_id();
    for (const auto& partner : record.partners()) {
      EXPECT_TRUE(partner.outcome() == "ok" || partner.outcome() == "not_asked") << partner.outcome() << ": frame " << record.frame_id() << ", agent_" << partner.agent_id() << "\n" << logs;
    }
  }
}

}  // namespace
}  // namespace actformer
