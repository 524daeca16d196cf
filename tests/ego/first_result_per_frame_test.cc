// FirstResultPerFrame forwards a frame id's first result only, counts the
// repeats, and forgets the lowest ids beyond its capacity.

#include <gtest/gtest.h>

#include "ego/first_result_per_frame.h"

namespace actformer::ego {
namespace {

struct Counting final : FrameObserver {
  std::vector<uint64_t> seen;
  void on_frame(const FrameResult& result, config::FrameRecord&) override { seen.push_back(result.detections.frame_id()); }
};

void finish(FirstResultPerFrame& once, uint64_t frame_id) {
  const geometry::BevGridSpec grid{};
  msg::Detections detections;
  detections.frame_id(frame_id);
  const std::vector<FusedCell> fused;
  const std::vector<CameraSelection> selections;
  const FrameState state{};
  config::FrameRecord record;
  once.on_frame({grid, detections, fused, selections, state}, record);
}

TEST(FirstResultPerFrame, ARestartedWorldsFramesAreNotCountedTwice) {
  auto first = std::make_shared<Counting>(), second = std::make_shared<Counting>();
  FirstResultPerFrame once({first, second});
  for (uint64_t f : {0, 1, 2, 3, 0, 1, 2, 3, 4}) finish(once, f);
  EXPECT_EQ(first->seen, (std::vector<uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(second->seen, first->seen);
  EXPECT_EQ(once.repeated(), 4u);
}

TEST(FirstResultPerFrame, RemembersAtMostItsCapacity) {
  auto observer = std::make_shared<Counting>();
  FirstResultPerFrame once({observer}, /*capacity=*/3);
  for (uint64_t f : {10, 11, 12, 13}) finish(once, f);
  finish(once, 13);  // remembered: held back
  finish(once, 10);  // forgotten, the lowest: forwarded again
  EXPECT_EQ(observer->seen, (std::vector<uint64_t>{10, 11, 12, 13, 10}));
  EXPECT_EQ(once.repeated(), 1u);
}

}  // namespace
}  // namespace actformer::ego
