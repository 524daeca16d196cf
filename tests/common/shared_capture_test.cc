// SharedCapture: the nodes of one vehicle process capture each frame once.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "common/vehicle/shared_capture.h"

namespace actformer::vehicle {
namespace {

// Counts captures; each takes `delay` and returns the frame id as its pose's x.
class CountingSource final : public SensorSource {
 public:
  explicit CountingSource(std::chrono::milliseconds delay = std::chrono::milliseconds(0)) : delay_(delay) {}
  Result<FrameFeatures> capture(const FrameTick& tick) override {
    ++calls;
    std::this_thread::sleep_for(delay_);
    if (tick.frame_id == 99) return Status::io("frame 99 cannot be made");
    FrameFeatures f;
    f.frame_id = tick.frame_id;
    f.world_T_vehicle(0, 3) = static_cast<double>(tick.frame_id);
    return f;
  }
  std::atomic<int> calls{0};

 private:
  std::chrono::milliseconds delay_;
};

TEST(SharedCapture, TwoNodesAskingForOneFrameCaptureItOnce) {
  auto source = std::make_shared<CountingSource>(std::chrono::milliseconds(50));
  SharedCapture shared(source);
  Result<FrameFeatures> a = Status::io(""), b = Status::io("");
  std::thread first([&] { a = shared.capture({7, 0, false, 1}); });
  std::thread second([&] { b = shared.capture({7, 0, false, 1}); });
  first.join();
  second.join();
  ASSERT_TRUE(a.is_ok());
  ASSERT_TRUE(b.is_ok());
  EXPECT_EQ(a->world_T_vehicle(0, 3), 7.0);
  EXPECT_EQ(b->world_T_vehicle(0, 3), 7.0);
  EXPECT_EQ(source->calls, 1);
  EXPECT_EQ(shared.captures(), 1u);
  EXPECT_EQ(shared.shared(), 1u);
}

TEST(SharedCapture, AnotherRunOrFrameIsCapturedAgain) {
  auto source = std::make_shared<CountingSource>();
  SharedCapture shared(source);
  ASSERT_TRUE(shared.capture({1, 0, false, 1}).is_ok());
  ASSERT_TRUE(shared.capture({2, 0, false, 1}).is_ok());
  ASSERT_TRUE(shared.capture({1, 0, false, 2}).is_ok());  // a restarted world: frame 1 of run 2
  EXPECT_EQ(source->calls, 3);
}

TEST(SharedCapture, AFailureIsSharedLikeAResult) {
  auto source = std::make_shared<CountingSource>();
  SharedCapture shared(source);
  EXPECT_FALSE(shared.capture({99, 0, false, 1}).is_ok());
  const auto again = shared.capture({99, 0, false, 1});
  ASSERT_FALSE(again.is_ok());
  EXPECT_NE(again.status().message().find("frame 99"), std::string::npos);
  EXPECT_EQ(source->calls, 1);
}

TEST(SharedCapture, KeepsOnlyTheLastFrames) {
  auto source = std::make_shared<CountingSource>();
  SharedCapture shared(source, 2);
  for (uint64_t f = 1; f <= 4; ++f) ASSERT_TRUE(shared.capture({f, 0, false, 1}).is_ok());
  ASSERT_TRUE(shared.capture({4, 0, false, 1}).is_ok());  // still held
  EXPECT_EQ(source->calls, 4);
  ASSERT_TRUE(shared.capture({1, 0, false, 1}).is_ok());  // left the window: made again, counted
  EXPECT_EQ(source->calls, 5);
  EXPECT_EQ(shared.recaptured(), 1u);
}

}  // namespace
}  // namespace actformer::vehicle
