#include "ego/frame_recorder.h"

#include <google/protobuf/util/delimited_message_util.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "ego/frame_outputs.h"
#include "ego/pictures.h"

namespace actformer::ego {
namespace {

GroundTruthBox from_record(const config::Box& r) {
  GroundTruthBox g;
  g.box.object_class = r.object_class();
  g.box.center = Eigen::Vector3f(r.x(), r.y(), r.z());
  g.box.size = Eigen::Vector3f(r.length(), r.width(), r.height());
  g.box.yaw = r.yaw();
  g.box.score = r.score();
  g.visible = r.visible();
  return g;
}

}  // namespace

Result<std::unique_ptr<FrameRecorder>> FrameRecorder::create(RecorderOptions options) {
  std::unique_ptr<FrameRecorder> recorder(new FrameRecorder(std::move(options)));
  const RecorderOptions& o = recorder->options_;
  if (!o.record_path.empty()) {
    recorder->records_.open(o.record_path, std::ios::binary | std::ios::trunc);
    if (!recorder->records_) return Status::io(o.record_path + ": cannot write records");
  }
  if (!o.picture_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(o.picture_dir, error);
    if (error) return Status::io(o.picture_dir + ": " + error.message());
  }
  return recorder;
}

void FrameRecorder::on_frame(const FrameResult& result, config::FrameRecord& record) {
  if (records_.is_open()) {
    google::protobuf::util::SerializeDelimitedToOstream(record, &records_);
    records_.flush();
  }
  if (!options_.picture_dir.empty() && options_.picture_every > 0 && record.frame_id() % options_.picture_every == 0) {
    write_pictures(result, record);
  }
}

void FrameRecorder::write_pictures(const FrameResult& result, const config::FrameRecord& record) const {
  char prefix[64];
  std::snprintf(prefix, sizeof prefix, "/frame_%05llu", static_cast<unsigned long long>(record.frame_id()));
  const std::string base = options_.picture_dir + prefix;
  std::map<uint32_t, std::vector<const CameraSelection*>> by_agent;
  for (const CameraSelection& s : result.selections) by_agent[s.camera.agent_id].push_back(&s);
  for (const auto& [agent, cams] : by_agent) {
    write_interest_map(base + "_interest_agent_" + std::to_string(agent) + ".png", result.grid, cams);
  }
  std::vector<GroundTruthBox> truth;
  for (const config::Box& b : record.ground_truth()) truth.push_back(from_record(b));
  write_fused_bev(base + "_bev.png", result.grid, result.fused, boxes_of(result.detections), truth);
}

}  // namespace actformer::ego
