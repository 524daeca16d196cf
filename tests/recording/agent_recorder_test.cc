// The AgentRecorder on a hand-made captured frame: its channels and frames
// are the partner's own (frame_names.h), nothing of the ego's; every
// message carries the tick's stamp; the images are downscaled JPEG that
// OpenCV decodes; the poses are the captured ones; a writer that cannot
// keep up drops whole frames and counts them, never blocking the caller;
// one that falls behind runs at normal priority until it catches up; an
// image no sink wants is not encoded; and one that holds its frames until
// an ego is done with them writes each once frame_done says so.

#include "recording/run/agent_recorder.h"

#include <gtest/gtest.h>

#include <sched.h>

#include <algorithm>

#include <condition_variable>
#include <mutex>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "common/geometry/rigid_transform.h"
#include "foxglove/CompressedImage.pb.h"
#include "foxglove/FrameTransforms.pb.h"

namespace actformer::recording {
namespace {

// Keeps what it is given, by topic; with `hold`, every write waits until released.
class KeepingSink final : public ChannelSink {
 public:
  Result<uint16_t> add_channel(const Channel& channel) override {
    std::lock_guard lock(mutex_);
    topics.push_back(channel.topic);
    schemas.push_back(channel.schema.name);
    messages.emplace_back();
    return static_cast<uint16_t>(topics.size() - 1);
  }
  Status write(uint16_t id, uint64_t log_time_ns, std::string_view payload) override {
    std::unique_lock lock(mutex_);
    ++writes_started;
    started_.notify_all();
    released_.wait(lock, [this] { return !hold; });
    messages.at(id).emplace_back(log_time_ns, std::string(payload));
    policies.push_back(sched_getscheduler(0));
    return Status::ok();
  }
  void release() {
    {
      std::lock_guard lock(mutex_);
      hold = false;
    }
    released_.notify_all();
  }
  // Waits until a write has begun (and is held, with `hold`).
  void wait_for_a_write() {
    std::unique_lock lock(mutex_);
    started_.wait(lock, [this] { return writes_started > 0; });
  }
  int index_of(const std::string& topic) const {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (topics[i] == topic) return static_cast<int>(i);
    }
    return -1;
  }
  bool wants(uint16_t) const override { return wanted; }
  bool hold = false;
  bool wanted = true;  // false: as a live view nobody watches
  std::vector<std::string> topics, schemas;
  std::vector<std::vector<std::pair<uint64_t, std::string>>> messages;
  std::vector<int> policies;  // the scheduling policy of the thread of each write
  int writes_started = 0;

 private:
  std::mutex mutex_;
  std::condition_variable released_, started_;
};

vehicle::FrameFeatures captured_frame() {
  vehicle::FrameFeatures frame;
  frame.frame_id = 7;
  frame.capture_stamp_ns = 123;  // the agent's own clock: not what the channels carry
  frame.world_T_vehicle = geometry::make_transform({10.0, -4.0, 0.0}, 0.5);
  for (const char* name : {"CAM_FRONT", "CAM_BACK"}) {
    vehicle::CameraFeatures cam;
    cam.name = name;
    cam.camera.width = 640;
    cam.camera.height = 480;
    cam.camera.vehicle_T_camera = geometry::make_transform({1.5, 0.0, 1.6}, name[4] == 'F' ? 0.0 : 3.14159);
    cam.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(20, 140, 220));
    frame.cameras.push_back(cam);
  }
  return frame;
}

TEST(AgentRecorder, RecordsItsOwnCamerasAndPosesUnderItsOwnNamesAtTheTickStamp) {
  auto sink = std::make_shared<KeepingSink>();
  AgentRecorder recorder(3, {sink}, FrameWriterOptions{ImageEncoding{160, 80}});
  const vehicle::FrameTick tick{7, 1'700'000'000'000'000'007ull, false, 0};
  recorder.on_frame(tick, captured_frame());
  recorder.flush();

  EXPECT_EQ(sink->topics, (std::vector<std::string>{"/agent_3/tf", "/agent_3/camera/CAM_FRONT", "/agent_3/camera/CAM_BACK"}));
  EXPECT_EQ(sink->schemas, (std::vector<std::string>{"foxglove.FrameTransforms", "foxglove.CompressedImage", "foxglove.CompressedImage"}));
  for (const auto& channel : sink->messages) {
    ASSERT_EQ(channel.size(), 1u);
    EXPECT_EQ(channel[0].first, tick.stamp_ns);
  }
  foxglove::FrameTransforms tf;
  ASSERT_TRUE(tf.ParseFromString(sink->messages[0][0].second));
  ASSERT_EQ(tf.transforms_size(), 3);
  EXPECT_EQ(tf.transforms(0).parent_frame_id(), "world");
  EXPECT_EQ(tf.transforms(0).child_frame_id(), "agent_3_own");
  EXPECT_DOUBLE_EQ(tf.transforms(0).translation().x(), 10.0);
  EXPECT_DOUBLE_EQ(tf.transforms(0).translation().y(), -4.0);
  EXPECT_NEAR(tf.transforms(0).rotation().z(), std::sin(0.25), 1e-12);
  EXPECT_NEAR(tf.transforms(0).rotation().w(), std::cos(0.25), 1e-12);
  EXPECT_EQ(tf.transforms(2).parent_frame_id(), "agent_3_own");
  EXPECT_EQ(tf.transforms(2).child_frame_id(), "agent_3_own/CAM_BACK");
  EXPECT_EQ(tf.transforms(0).timestamp().seconds(), 1'700'000'000);
  EXPECT_EQ(tf.transforms(0).timestamp().nanos(), 7);

  foxglove::CompressedImage image;
  ASSERT_TRUE(image.ParseFromString(sink->messages[1][0].second));
  EXPECT_EQ(image.frame_id(), "agent_3_own/CAM_FRONT");
  EXPECT_EQ(image.format(), "jpeg");
  const cv::Mat decoded = cv::imdecode(std::vector<uint8_t>(image.data().begin(), image.data().end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(decoded.cols, 160);
  EXPECT_EQ(decoded.rows, 120);
  EXPECT_NEAR(decoded.at<cv::Vec3b>(60, 80)[2], 220, 4);
  EXPECT_EQ(recorder.counters().frames, 1u);
  EXPECT_EQ(recorder.counters().messages, 3u);
}

TEST(AgentRecorder, AWriterThatCannotKeepUpDropsWholeFramesAndNeverBlocksTheCaller) {
  auto sink = std::make_shared<KeepingSink>();
  sink->hold = true;
  AgentRecorder recorder(1, {sink}, FrameWriterOptions{ImageEncoding{}, /*background=*/false, /*max_pending=*/2});
  const vehicle::FrameFeatures frame = captured_frame();
  for (uint64_t f = 0; f < 10; ++f) recorder.on_frame({f, 1000 + f, false, 0}, frame);  // returns although nothing is written
  EXPECT_EQ(recorder.counters().frames_dropped, 8u);
  sink->release();
  recorder.flush();
  EXPECT_EQ(recorder.counters().frames, 2u);
  const int front = sink->index_of("/agent_1/camera/CAM_FRONT");
  ASSERT_GE(front, 0);
  ASSERT_EQ(sink->messages[front].size(), 2u);
  EXPECT_EQ(sink->messages[front][0].first, 1000u);
  EXPECT_EQ(sink->messages[front][1].first, 1001u);
}

TEST(AgentRecorder, AnImageNoSinkWantsIsNotEncodedAndIsCounted) {
  auto unwatched = std::make_shared<KeepingSink>();
  unwatched->wanted = false;
  AgentRecorder recorder(1, {unwatched}, FrameWriterOptions{ImageEncoding{}, /*background=*/false});
  const vehicle::FrameFeatures frame = captured_frame();
  for (uint64_t f = 0; f < 3; ++f) recorder.on_frame({f, 1000 + f, false, 0}, frame);
  recorder.flush();
  // The first image of a topic is written, so that its channel exists; after that, none.
  const int front = unwatched->index_of("/agent_1/camera/CAM_FRONT");
  ASSERT_GE(front, 0);
  EXPECT_EQ(unwatched->messages[front].size(), 1u);
  EXPECT_EQ(recorder.counters().images_unwatched, 4u);  // 2 cameras x frames 1, 2
  EXPECT_EQ(recorder.counters().write_errors, 0u);
  EXPECT_EQ(unwatched->messages[unwatched->index_of("/agent_1/tf")].size(), 3u) << "the small messages all go";

  auto file = std::make_shared<KeepingSink>();  // beside a file, the images are made for the file
  AgentRecorder both(1, {file, unwatched}, FrameWriterOptions{ImageEncoding{}, /*background=*/false});
  for (uint64_t f = 0; f < 3; ++f) both.on_frame({f, 1000 + f, false, 0}, frame);
  both.flush();
  EXPECT_EQ(file->messages[file->index_of("/agent_1/camera/CAM_FRONT")].size(), 3u);
  EXPECT_EQ(both.counters().images_unwatched, 0u);
}

// At idle priority while it keeps up; 3 frames behind, the writer runs
// normally until the queue is drained, and no frame is lost.
TEST(AgentRecorder, AWriterThatFallsBehindRunsAtNormalPriorityUntilItCatchesUp) {
  auto sink = std::make_shared<KeepingSink>();
  sink->hold = true;
  AgentRecorder recorder(1, {sink}, FrameWriterOptions{ImageEncoding{}, /*background=*/true, /*max_pending=*/16});
  const vehicle::FrameFeatures frame = captured_frame();
  recorder.on_frame({0, 1000, false, 0}, frame);
  sink->wait_for_a_write();  // frame 0 began alone: at idle priority
  for (uint64_t f = 1; f < 12; ++f) recorder.on_frame({f, 1000 + f, false, 0}, frame);
  sink->release();
  recorder.flush();
  ASSERT_FALSE(sink->policies.empty());
  if (sink->policies.front() != SCHED_IDLE) GTEST_SKIP() << "this machine refuses SCHED_IDLE";
  EXPECT_EQ(recorder.counters().frames, 12u);
  EXPECT_EQ(recorder.counters().frames_dropped, 0u);
  EXPECT_EQ(recorder.counters().priority_raised, 1u);
  EXPECT_NE(std::find(sink->policies.begin(), sink->policies.end(), SCHED_OTHER), sink->policies.end()) << "it never caught up at normal priority";
  EXPECT_EQ(sink->policies.back(), SCHED_IDLE) << "drained, it is back at idle priority";
}

std::size_t front_images(KeepingSink& sink) {
  const int front = sink.index_of("/agent_1/camera/CAM_FRONT");
  return front < 0 ? 0 : sink.messages[front].size();
}

// Written at once until frame_done shows an ego runs; then each frame
// waits for its own, or for the next frame if its frame_done never comes;
// flush() lets the last one go.
TEST(AgentRecorder, AHoldingWriterWritesEachFrameOnceTheRunIsDoneWithIt) {
  auto sink = std::make_shared<KeepingSink>();
  FrameWriterOptions options{ImageEncoding{}, /*background=*/true};
  options.hold_until_done = true;
  AgentRecorder recorder(1, {sink}, options);
  const vehicle::FrameFeatures frame = captured_frame();
  recorder.on_frame({0, 1000, false, 0}, frame);
  recorder.flush();
  EXPECT_EQ(front_images(*sink), 1u) << "no frame_done yet: written at once";

  recorder.frame_done(0);
  recorder.on_frame({1, 1001, false, 0}, frame);  // held: frame 1 is not done
  recorder.on_frame({2, 1002, false, 0}, frame);  // lets 1 go, holds 2
  EXPECT_EQ(recorder.counters().written_before_done, 1u);
  recorder.frame_done(2);                         // lets 2 go
  recorder.on_frame({3, 1003, false, 0}, frame);  // held
  recorder.frame_done(5);                         // a later frame's frame_done covers it too
  recorder.on_frame({4, 1004, false, 0}, frame);  // already done (4 <= 5): at once
  recorder.on_frame({6, 1006, false, 0}, frame);  // held
  recorder.flush();                               // lets 6 go
  EXPECT_EQ(front_images(*sink), 6u);
  EXPECT_EQ(recorder.counters().written_before_done, 1u);
  EXPECT_EQ(recorder.counters().held_until_done, 2u) << "frames 2 and 3";
  EXPECT_EQ(recorder.counters().frames_dropped, 0u);
  const int front = sink->index_of("/agent_1/camera/CAM_FRONT");
  std::vector<uint64_t> stamps;
  for (const auto& m : sink->messages[front]) stamps.push_back(m.first);
  EXPECT_EQ(stamps, (std::vector<uint64_t>{1000, 1001, 1002, 1003, 1004, 1006})) << "in the order submitted";
}

// A frame held is not written before its frame_done (the writer's thread is idle meanwhile).
TEST(AgentRecorder, AHeldFrameIsNotWrittenBeforeAnEgoIsDoneWithIt) {
  auto sink = std::make_shared<KeepingSink>();
  FrameWriterOptions options{ImageEncoding{}, /*background=*/true};
  options.hold_until_done = true;
  AgentRecorder recorder(1, {sink}, options);
  recorder.frame_done(0);
  recorder.on_frame({1, 1001, false, 0}, captured_frame());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(recorder.counters().frames, 0u);
  recorder.frame_done(1);
  for (int i = 0; i < 500 && recorder.counters().frames == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(recorder.counters().frames, 1u) << "written on its frame_done, without a flush";
  EXPECT_EQ(recorder.counters().written_before_done, 0u);
  EXPECT_EQ(recorder.counters().held_until_done, 1u);
}

}  // namespace
}  // namespace actformer::recording
