#include "sim_harness/grading/grader.h"

#include <map>
#include <set>

#include <spdlog/spdlog.h>

#include "common/config/scenario_loader.h"
#include "ego/frame_outputs.h"

namespace actformer::grading {
namespace {

std::vector<geometry::PinholeCamera> quarter(std::vector<geometry::PinholeCamera> rig) {
  for (geometry::PinholeCamera& cam : rig) {
    cam.width = std::max(1, cam.width / 4);
    cam.height = std::max(1, cam.height / 4);
    cam.fx /= 4;
    cam.fy /= 4;
    cam.cx /= 4;
    cam.cy /= 4;
  }
  return rig;
}

}  // namespace

Grader::Grader(const config::Scenario& scenario, uint32_t ego_id, std::shared_ptr<const sim::WorldHistory> history)
    : ego_id_(ego_id),
      connected_(scenario.connected().count()),
      history_(std::move(history)),
      town_(sim::build_town(scenario.town(), scenario.seed())),
      renderer_(town_),
      small_rig_(quarter(config::camera_rig_of(scenario))) {}

std::set<uint32_t> Grader::visible_actors(const sim::WorldFrame& frame) const {
  std::set<uint32_t> visible;
  for (int k = 0; k < connected_ && k < static_cast<int>(frame.actors.size()); ++k) {
    std::vector<sim::CameraBuffers> buffers;
    renderer_.render_rig(small_rig_, sim::vehicle_pose_of(frame.actors[k]), frame.actors, static_cast<uint32_t>(k), buffers);
    for (const sim::CameraBuffers& b : buffers) {
      std::map<int32_t, int> counts;
      for (int y = 0; y < b.instance.rows; ++y) {
        const int32_t* row = b.instance.ptr<int32_t>(y);
        for (int x = 0; x < b.instance.cols; ++x) ++counts[row[x]];
      }
      for (const auto& [id, n] : counts) {
        if (id > sim::kNoInstance && id < sim::kBuildingInstanceBase && n >= 3) visible.insert(static_cast<uint32_t>(id - 1));
      }
    }
  }
  return visible;
}

std::vector<GroundTruthBox> ground_truth_in_range(const sim::WorldFrame& frame, uint32_t ego_id, const geometry::BevGridSpec& grid,
                                                  const std::set<uint32_t>& visible) {
  const sim::ActorBox& ego = frame.actors[ego_id];
  const geometry::Mat4 ego_T_world = geometry::inverse_rigid(sim::vehicle_pose_of(ego));
  std::vector<GroundTruthBox> truth;
  for (const sim::ActorBox& a : frame.actors) {
    if (a.id == ego_id) continue;
    const Eigen::Vector3d c = (ego_T_world * a.center.homogeneous()).head<3>();
    if (c.x() < grid.x_min || c.x() > grid.x_max || c.y() < grid.y_min || c.y() > grid.y_max) continue;
    GroundTruthBox g;
    g.box.object_class = static_cast<int>(a.actor_class);
    g.box.center = c.cast<float>();
    g.box.size = a.size.cast<float>();
    g.box.yaw = static_cast<float>(a.yaw - ego.yaw);
    g.visible = visible.count(a.id) > 0;
    truth.push_back(g);
  }
  return truth;
}

std::vector<GroundTruthBox> Grader::ground_truth(const sim::WorldFrame& frame, const geometry::BevGridSpec& grid) const {
  return ground_truth_in_range(frame, ego_id_, grid, visible_actors(frame));
}

void Grader::on_frame(const ego::FrameResult& result, config::FrameRecord& record) {
  const std::shared_ptr<const sim::WorldFrame> frame = history_->find(result.detections.frame_id());
  if (!frame || frame->actors.size() <= ego_id_) {
    ++ungraded_;
    spdlog::warn("grader: frame {} is not in the world history; not graded", result.detections.frame_id());
    return;
  }
  const std::vector<GroundTruthBox> truth = ground_truth(*frame, result.grid);
  evaluator_.add_frame(ego::boxes_of(result.detections), truth);
  for (const GroundTruthBox& g : truth) *record.add_ground_truth() = ego::to_record(g.box, g.visible);
}

nlohmann::json grader_stats(const Grader& grader) {
  const ApEvaluator& eval = grader.evaluator();
  return {{"ap50", eval.average_precision(0, Category::kVehicle, false)},
          {"ap70", eval.average_precision(1, Category::kVehicle, false)},
          {"ap50_visible", eval.average_precision(0, Category::kVehicle, true)},
          {"ap70_visible", eval.average_precision(1, Category::kVehicle, true)},
          {"ap50_pedestrian", eval.average_precision(0, Category::kPedestrian, false)},
          {"gt_vehicles", eval.ground_truth_count(Category::kVehicle, false)},
          {"gt_vehicles_visible", eval.ground_truth_count(Category::kVehicle, true)},
          {"ungraded_frames", grader.ungraded_frames()}};
}

}  // namespace actformer::grading
