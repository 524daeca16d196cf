// The agent's frame ring on its own: it keeps the newest `capacity` frames,
// a frame not newer than the newest (a world restart) empties it first, and
// a frame being served outlives the ring moving on.

#include <gtest/gtest.h>

#include "common/vehicle/frame_ring.h"

namespace actformer::vehicle {
namespace {

std::shared_ptr<const FrameFeatures> frame(uint64_t id) {
  auto f = std::make_shared<FrameFeatures>();
  f->frame_id = id;
  return f;
}

TEST(FrameRing, KeepsTheNewestFramesUpToItsCapacity) {
  FrameRing ring(4);
  EXPECT_FALSE(ring.span());
  for (uint64_t id = 1; id <= 6; ++id) ring.push(frame(id));
  EXPECT_EQ(*ring.span(), (std::pair<uint64_t, uint64_t>{3, 6}));
  EXPECT_EQ(ring.find(2), nullptr);
  ASSERT_NE(ring.find(3), nullptr);
  EXPECT_EQ(ring.find(3)->frame_id, 3u);
}

TEST(FrameRing, AFrameNotNewerThanTheNewestEmptiesTheRingFirst) {
  FrameRing ring(4);
  for (uint64_t id = 10; id <= 12; ++id) ring.push(frame(id));
  ring.push(frame(12));  // the same frame again: a restarted world's
  EXPECT_EQ(*ring.span(), (std::pair<uint64_t, uint64_t>{12, 12}));
  ring.push(frame(0));
  EXPECT_EQ(*ring.span(), (std::pair<uint64_t, uint64_t>{0, 0}));
  EXPECT_EQ(ring.find(11), nullptr);
}

TEST(FrameRing, AServedFrameOutlivesTheRingMovingOn) {
  FrameRing ring(1);
  ring.push(frame(1));
  const std::shared_ptr<const FrameFeatures> served = ring.find(1);
  ring.push(frame(2));
  EXPECT_EQ(ring.find(1), nullptr);
  ASSERT_NE(served, nullptr);
  EXPECT_EQ(served->frame_id, 1u);
}

}  // namespace
}  // namespace actformer::vehicle
