// The RunRecorder on a hand-made frame, into a sink that keeps what it is
// given. Every message is parsed back with a DescriptorPool built from the
// schema the channel carries (protobuf's own reader), and its content is
// checked against values worked out here: the transforms' quaternions from
// the yaw in closed form, the grids' cells at their row-major offsets, the
// JPEG decoded by OpenCV, each link's bytes summed by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <opencv2/imgcodecs.hpp>

#include "common/geometry/pinhole_camera.h"
#include "common/protocol/messages_io.h"
#include "ego/frame_outputs.h"
#include "recording/run/run_recorder.h"

namespace actformer::recording {
namespace {

struct Captured {
  Channel channel;
  std::vector<std::pair<uint64_t, std::string>> messages;
};

class CapturingSink final : public ChannelSink {
 public:
  Result<uint16_t> add_channel(const Channel& channel) override {
    for (const Captured& c : channels) {
      if (c.channel.topic == channel.topic) return Status::invalid_argument("added twice: " + channel.topic);
    }
    channels.push_back({channel, {}});
    return static_cast<uint16_t>(channels.size() - 1);
  }
  Status write(uint16_t id, uint64_t log_time_ns, std::string_view payload) override {
    if (id >= channels.size()) return Status::not_found("channel");
    channels[id].messages.emplace_back(log_time_ns, std::string(payload));
    return Status::ok();
  }
  const Captured* find(const std::string& topic) const {
    for (const Captured& c : channels) {
      if (c.channel.topic == topic) return &c;
    }
    return nullptr;
  }
  std::vector<Captured> channels;
};

// The message as a reader that has only the channel's schema would see it.
class SchemaReader {
 public:
  explicit SchemaReader(const Schema& schema) {
    google::protobuf::FileDescriptorSet set;
    EXPECT_TRUE(set.ParseFromString(schema.data));
    for (const auto& file : set.file()) EXPECT_NE(pool_.BuildFile(file), nullptr) << file.name();
    type_ = pool_.FindMessageTypeByName(schema.name);
    EXPECT_NE(type_, nullptr) << schema.name;
  }
  std::unique_ptr<google::protobuf::Message> parse(const std::string& payload) {
    std::unique_ptr<google::protobuf::Message> m(factory_.GetPrototype(type_)->New());
    EXPECT_TRUE(m->ParseFromString(payload));
    return m;
  }

 private:
  google::protobuf::DescriptorPool pool_;
  google::protobuf::DynamicMessageFactory factory_;
  const google::protobuf::Descriptor* type_ = nullptr;
};

const google::protobuf::Message& sub(const google::protobuf::Message& m, const std::string& field) {
  return m.GetReflection()->GetMessage(m, m.GetDescriptor()->FindFieldByName(field));
}
double number(const google::protobuf::Message& m, const std::string& field) {
  const auto* f = m.GetDescriptor()->FindFieldByName(field);
  switch (f->cpp_type()) {
    case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE: return m.GetReflection()->GetDouble(m, f);
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT32: return m.GetReflection()->GetUInt32(m, f);
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT64: return static_cast<double>(m.GetReflection()->GetUInt64(m, f));
    case google::protobuf::FieldDescriptor::CPPTYPE_ENUM: return m.GetReflection()->GetEnumValue(m, f);
    default: ADD_FAILURE() << field; return 0;
  }
}
std::string text(const google::protobuf::Message& m, const std::string& field) {
  return m.GetReflection()->GetString(m, m.GetDescriptor()->FindFieldByName(field));
}
const google::protobuf::Message& item(const google::protobuf::Message& m, const std::string& field, int i) {
  return m.GetReflection()->GetRepeatedMessage(m, m.GetDescriptor()->FindFieldByName(field), i);
}
int count(const google::protobuf::Message& m, const std::string& field) {
  return m.GetReflection()->FieldSize(m, m.GetDescriptor()->FindFieldByName(field));
}

constexpr uint64_t kStamp = 1'700'000'000'123'456'789ULL;

struct Fixture {
  geometry::BevGridSpec grid;
  ego::FrameState frame;
  std::vector<ego::FusedCell> fused;
  std::vector<ego::CameraSelection> selections;
  msg::Detections detections;
  config::FrameRecord record;

  Fixture() {
    grid.rows = grid.cols = 4;
    frame.tick.stamp_ns = kStamp;
    frame.world_T_ego = geometry::make_transform({10, 20, 0}, 0.5);
    vehicle::CameraFeatures own;
    own.name = "CAM_FRONT";
    own.camera.width = 640;
    own.camera.height = 360;
    own.camera.fx = own.camera.fy = 300;
    own.camera.vehicle_T_camera = geometry::camera_mount({1.5, 0, 1.6}, 0.0);
    own.image = cv::Mat(360, 640, CV_8UC3, cv::Scalar(30, 120, 200));
    frame.own.cameras.push_back(own);
    msg::AgentPose pose;
    pose.agent_id(2);
    pose.world_T_vehicle(protocol::to_msg(geometry::make_transform({-5, 3, 0}, -1.0)));
    pose.cameras().push_back(protocol::camera_info(0, "CAM_BACK", own.camera, 8, 32, msg::CODEC_FP16));
    frame.poses[2] = pose;
    fused.resize(grid.num_cells());
    fused[5].objectness = {0.5f, 0.2f, 0.f, 0.f};
    fused[5].weight = 1;
    fused[6].objectness = {0.9f, 0.f, 0.f, 0.f};  // no weight: nothing sampled there
    ego::CameraSelection sel;
    sel.camera.agent_id = 2;
    sel.hits.cells = {0, 5};
    sel.scores = {0.3f, 0.9f};
    selections.push_back(sel);
    ego::BevBox box;
    box.center = {12, -3, 0.8f};
    box.size = {4.5f, 1.9f, 1.6f};
    box.yaw = 0.25f;
    box.score = 0.6f;
    detections = ego::detections_message(0, 7, {box});
    record.set_frame_id(7);
    record.set_run_mode(config::MODE_ACTIVE);
    *record.add_detections() = ego::to_record(box, true);
    for (const auto& [outgoing, payload, overhead] : {std::tuple{true, 100, 10}, {false, 1000, 50}, {false, 7, 1}}) {
      config::TopicBytes* b = record.add_bytes();
      b->set_peer("agent_2");
      b->set_outgoing(outgoing);
      b->set_payload_bytes(payload);
      b->set_overhead_bytes(overhead);
    }
    config::PartnerOutcome* p = record.add_partners();
    p->set_agent_id(2);
    config::set_outcome(*p, config::OUTCOME_OK);
    p->set_request_to_response_ms(12.5);
  }
  ego::FrameResult result() const { return {grid, detections, fused, selections, frame}; }
};

TEST(RunRecorder, WritesEveryChannelOfAFrameWithItsSchema) {
  auto sink = std::make_shared<CapturingSink>();
  RunRecorder recorder(0, {sink});
  Fixture f;
  recorder.on_frame(f.result(), f.record);
  std::vector<std::string> topics;
  for (const Captured& c : sink->channels) {
    topics.push_back(c.channel.topic);
    EXPECT_EQ(c.messages.size(), 1u) << c.channel.topic;
    EXPECT_EQ(c.messages.front().first, kStamp) << c.channel.topic;
    EXPECT_EQ(c.channel.message_encoding, "protobuf");
    SchemaReader reader(c.channel.schema);
    (void)reader.parse(c.messages.front().second);
  }
  std::sort(topics.begin(), topics.end());
  EXPECT_EQ(topics, (std::vector<std::string>{"/ego_0/camera/CAM_FRONT", "/ego_0/detections", "/ego_0/fused_bev", "/ego_0/ground_truth",
                                              "/ego_0/interest/agent_2", "/ego_0/stats", "/tf"}));
  EXPECT_EQ(sink->find("/tf")->channel.schema.name, "foxglove.FrameTransforms");
  EXPECT_EQ(sink->find("/ego_0/fused_bev")->channel.schema.name, "foxglove.Grid");
  EXPECT_EQ(sink->find("/ego_0/stats")->channel.schema.name, "actformer.recording.FrameStats");
  recorder.on_frame(f.result(), f.record);  // channels are added once
  EXPECT_EQ(sink->channels.size(), topics.size());
  EXPECT_EQ(sink->find("/ego_0/stats")->messages.size(), 2u);
}

TEST(RunRecorder, TransformsPlaceTheVehiclesAndTheirCameras) {
  auto sink = std::make_shared<CapturingSink>();
  RunRecorder recorder(0, {sink});
  Fixture f;
  recorder.on_frame(f.result(), f.record);
  const Captured& tf = *sink->find("/tf");
  SchemaReader reader(tf.channel.schema);
  auto m = reader.parse(tf.messages.front().second);
  std::map<std::string, const google::protobuf::Message*> by_child;
  for (int i = 0; i < count(*m, "transforms"); ++i) {
    const auto& t = item(*m, "transforms", i);
    by_child[text(t, "child_frame_id")] = &t;
  }
  ASSERT_EQ(by_child.size(), 4u);
  const auto& ego = *by_child.at("ego_0");
  EXPECT_EQ(text(ego, "parent_frame_id"), "world");
  EXPECT_DOUBLE_EQ(number(sub(ego, "translation"), "x"), 10);
  EXPECT_DOUBLE_EQ(number(sub(ego, "translation"), "y"), 20);
  EXPECT_NEAR(number(sub(ego, "rotation"), "z"), std::sin(0.25), 1e-12);  // yaw 0.5 about z
  EXPECT_NEAR(number(sub(ego, "rotation"), "w"), std::cos(0.25), 1e-12);
  const auto& agent = *by_child.at("agent_2");
  EXPECT_NEAR(number(sub(agent, "rotation"), "z"), std::sin(-0.5), 1e-12);
  EXPECT_EQ(text(*by_child.at("ego_0/CAM_FRONT"), "parent_frame_id"), "ego_0");
  EXPECT_EQ(text(*by_child.at("agent_2/CAM_BACK"), "parent_frame_id"), "agent_2");
  EXPECT_DOUBLE_EQ(number(sub(*by_child.at("ego_0/CAM_FRONT"), "translation"), "z"), 1.6);
}

TEST(RunRecorder, GridsHoldTheCellsRowMajorFromTheGridCorner) {
  auto sink = std::make_shared<CapturingSink>();
  RunRecorder recorder(0, {sink});
  Fixture f;
  recorder.on_frame(f.result(), f.record);
  auto cells = [&](const std::string& topic) {
    const Captured& c = *sink->find(topic);
    SchemaReader reader(c.channel.schema);
    auto m = reader.parse(c.messages.front().second);
    EXPECT_EQ(number(*m, "column_count"), 4);
    EXPECT_EQ(number(*m, "cell_stride"), 4);
    EXPECT_EQ(number(*m, "row_stride"), 16);
    EXPECT_DOUBLE_EQ(number(sub(sub(*m, "pose"), "position"), "x"), f.grid.x_min);
    EXPECT_DOUBLE_EQ(number(sub(sub(*m, "pose"), "position"), "y"), f.grid.y_min);
    EXPECT_DOUBLE_EQ(number(sub(*m, "cell_size"), "x"), 25.6);
    EXPECT_EQ(number(item(*m, "fields", 0), "type"), 7);  // FLOAT32
    const std::string data = text(*m, "data");
    std::vector<float> v(data.size() / 4);
    std::memcpy(v.data(), data.data(), data.size());
    return v;
  };
  const std::vector<float> fused = cells("/ego_0/fused_bev");
  ASSERT_EQ(fused.size(), 16u);
  EXPECT_FLOAT_EQ(fused[1 * 4 + 1], 0.7f);  // row h = 1, column w = 1
  EXPECT_FLOAT_EQ(fused[6], 0.f);           // unsampled
  const std::vector<float> interest = cells("/ego_0/interest/agent_2");
  EXPECT_FLOAT_EQ(interest[0], 0.3f);
  EXPECT_FLOAT_EQ(interest[5], 0.9f);
  EXPECT_FLOAT_EQ(interest[15], 0.f);
}

TEST(RunRecorder, ImagesAreDownscaledJpegsAndBoxesAndBytesAsRecorded) {
  auto sink = std::make_shared<CapturingSink>();
  RunRecorder recorder(0, {sink}, RunRecorderOptions{ImageEncoding{160, 80}});
  Fixture f;
  recorder.on_frame(f.result(), f.record);
  const Captured& cam = *sink->find("/ego_0/camera/CAM_FRONT");
  SchemaReader image_reader(cam.channel.schema);
  auto image = image_reader.parse(cam.messages.front().second);
  EXPECT_EQ(text(*image, "format"), "jpeg");
  EXPECT_EQ(text(*image, "frame_id"), "ego_0/CAM_FRONT");
  const std::string jpeg = text(*image, "data");
  const cv::Mat decoded = cv::imdecode(std::vector<uint8_t>(jpeg.begin(), jpeg.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(decoded.cols, 160);
  EXPECT_EQ(decoded.rows, 90);
  EXPECT_NEAR(decoded.at<cv::Vec3b>(45, 80)[2], 200, 3);

  const Captured& dets = *sink->find("/ego_0/detections");
  SchemaReader scene_reader(dets.channel.schema);
  auto scene = scene_reader.parse(dets.messages.front().second);
  ASSERT_EQ(count(*scene, "deletions"), 1);
  EXPECT_EQ(number(item(*scene, "deletions", 0), "type"), 1);  // ALL
  ASSERT_EQ(count(*scene, "entities"), 1);
  const auto& cube = item(item(*scene, "entities", 0), "cubes", 0);
  EXPECT_NEAR(number(sub(sub(cube, "pose"), "position"), "x"), 12, 1e-6);
  EXPECT_NEAR(number(sub(sub(cube, "pose"), "orientation"), "z"), std::sin(0.125), 1e-6);
  EXPECT_NEAR(number(sub(cube, "size"), "x"), 4.5, 1e-6);

  const Captured& stats = *sink->find("/ego_0/stats");
  SchemaReader stats_reader(stats.channel.schema);
  auto s = stats_reader.parse(stats.messages.front().second);
  EXPECT_EQ(number(*s, "bytes_sent"), 110);
  EXPECT_EQ(number(*s, "bytes_received"), 1058);
  ASSERT_EQ(count(*s, "partners"), 1);
  EXPECT_EQ(number(item(*s, "partners", 0), "bytes_received"), 1058);
  EXPECT_EQ(text(item(*s, "partners", 0), "outcome"), "ok");
  EXPECT_EQ(text(*s, "mode"), "active");
}

TEST(RunRecorder, ASinkThatRefusesAChannelCostsOnlyThatSink) {
  struct Refusing final : ChannelSink {
    Result<uint16_t> add_channel(const Channel&) override { return Status::invalid_argument("no"); }
    Status write(uint16_t, uint64_t, std::string_view) override { return Status::not_found("no"); }
  };
  auto good = std::make_shared<CapturingSink>();
  RunRecorder recorder(0, {std::make_shared<Refusing>(), good});
  Fixture f;
  recorder.on_frame(f.result(), f.record);
  EXPECT_EQ(good->channels.size(), 7u);
  EXPECT_EQ(recorder.counters().frames, 1u);
  EXPECT_EQ(recorder.counters().messages, 7u);
}

// In the background, the same messages arrive in the same order, once flushed.
TEST(RunRecorder, InTheBackgroundWritesWhatItWouldHaveWrittenInOrder) {
  auto direct = std::make_shared<CapturingSink>(), background = std::make_shared<CapturingSink>();
  Fixture f;
  {
    RunRecorder now(0, {direct});
    RunRecorder later(0, {background}, RunRecorderOptions{ImageEncoding{}, /*background=*/true, /*max_pending=*/8});
    for (int i = 0; i < 3; ++i) {
      now.on_frame(f.result(), f.record);
      later.on_frame(f.result(), f.record);
    }
    later.flush();
    EXPECT_EQ(later.counters().frames, 3u);
    EXPECT_EQ(later.counters().frames_dropped, 0u);
  }
  ASSERT_EQ(background->channels.size(), direct->channels.size());
  for (std::size_t c = 0; c < direct->channels.size(); ++c) {
    EXPECT_EQ(background->channels[c].channel.topic, direct->channels[c].channel.topic);
    EXPECT_EQ(background->channels[c].messages, direct->channels[c].messages) << direct->channels[c].channel.topic;
  }
}

// A sink that stalls holds at most max_pending frames back; the rest are
// dropped and counted, and the caller never waits.
TEST(RunRecorder, AStalledSinkCostsDroppedFramesNotTheCaller) {
  struct Stalled final : ChannelSink {
    std::mutex gate;
    Result<uint16_t> add_channel(const Channel&) override { return static_cast<uint16_t>(0); }
    Status write(uint16_t, uint64_t, std::string_view) override {
      std::lock_guard lock(gate);
      return Status::ok();
    }
  };
  auto stalled = std::make_shared<Stalled>();
  std::unique_lock hold(stalled->gate);
  RunRecorder recorder(0, {stalled}, RunRecorderOptions{ImageEncoding{}, /*background=*/true, /*max_pending=*/2});
  Fixture f;
  for (int i = 0; i < 10; ++i) recorder.on_frame(f.result(), f.record);  // returns although nothing is written
  EXPECT_EQ(recorder.counters().frames_dropped, 8u);
  hold.unlock();
  recorder.flush();
  EXPECT_EQ(recorder.counters().frames, 2u);
}

}  // namespace
}  // namespace actformer::recording
