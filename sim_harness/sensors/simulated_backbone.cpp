#include "sim_harness/sensors/simulated_backbone.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "common/features/semantic_layout.h"
#include "common/sampling/pillar_samples.h"
#include "sim_harness/world/rng.h"

namespace actformer::sim {
namespace {

using features::SemanticChannel;

struct ActorCue {
  const sim::ActorBox* actor = nullptr;
  Eigen::Vector3d center_cam = Eigen::Vector3d::Zero();   // noisy
  Eigen::Vector3d heading_cam = Eigen::Vector3d::Zero();
  long visible_pixels = 0;
  double outline_pixels = 0;  // area of the projected corners' hull
  bool missed = false;
};

double gaussian(sim::Rng& rng) {
  return std::sqrt(-2.0 * std::log(1.0 - rng.unit())) * std::cos(2.0 * 3.14159265358979323846 * rng.unit());
}

int poisson(sim::Rng& rng, double mean) {
  const double limit = std::exp(-mean);
  int k = 0;
  for (double p = rng.unit(); p > limit; p *= rng.unit()) ++k;
  return k;
}

uint64_t stream_of(uint32_t agent, uint64_t frame, uint32_t camera, uint64_t actor) {
  return ((static_cast<uint64_t>(agent) * 1000003u + frame) * 131u + camera) * 1000033u + actor;
}

double outline_area(const sim::ActorBox& a, const geometry::PinholeCamera& cam, const geometry::Mat4& camera_T_world) {
  std::vector<cv::Point2f> pixels;
  for (const Eigen::Vector3d& corner : sim::box_corners(a)) {
    const Eigen::Vector3d p = (camera_T_world * corner.homogeneous()).head<3>();
    if (p.z() < 0.1) return -1;  // partly behind the camera: treat as fully visible
    pixels.emplace_back(float(std::clamp(cam.fx * p.x() / p.z() + cam.cx, -1e5, 1e5)),
                        float(std::clamp(cam.fy * p.y() / p.z() + cam.cy, -1e5, 1e5)));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(pixels, hull);
  std::vector<cv::Point2f> clipped;
  const std::vector<cv::Point2f> image = {{0, 0}, {float(cam.width), 0}, {float(cam.width), float(cam.height)}, {0, float(cam.height)}};
  return cv::intersectConvexConvex(hull, image, clipped);
}

// A 2 x 2 blob of a random class on the visible surface.
void add_false_positive(sim::Rng& rng, const RenderedCamera& view, sampling::FeatureMap& map) {
  const int x = static_cast<int>(rng.index(static_cast<std::size_t>(std::max(1, map.width - 1))));
  const int y = static_cast<int>(rng.index(static_cast<std::size_t>(std::max(1, map.height - 1))));
  const int cls = static_cast<int>(rng.index(features::kNumClasses));
  const geometry::PinholeCamera& cam = view.camera;
  const double u = (x + 1.0) * view.camera.width / map.width, v = (y + 1.0) * view.camera.height / map.height;
  const float surface = map.pixel(x, y)[features::kSurfaceDepth] * features::kDepthScale;
  const double depth = std::min<double>(surface, rng.uniform(5, 40));
  const Eigen::Vector3d center((u - cam.cx) / cam.fx * depth, (v - cam.cy) / cam.fy * depth, depth);
  const double yaw = rng.uniform(-3.14159, 3.14159);
  const std::array<double, 3> size = cls == 2 ? std::array<double, 3>{0.6, 0.6, 1.75} : std::array<double, 3>{4.5, 1.9, 1.6};
  const float o = 0.6f;
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2 && x + dx < map.width && y + dy < map.height; ++dx) {
      float* f = map.pixel(x + dx, y + dy);
      std::fill(f, f + features::kBias, 0.f);
      f[cls] = o;
      f[features::kSurfaceDepth] = static_cast<float>(depth / features::kDepthScale);
      for (int k = 0; k < 3; ++k) f[features::kCenterX + k] = o * static_cast<float>(center[k] / features::kPositionScale);
      f[features::kHeadingX] = o * static_cast<float>(std::cos(yaw));
      f[features::kHeadingZ] = o * static_cast<float>(std::sin(yaw));
      for (int k = 0; k < 3; ++k) f[features::kLength + k] = o * static_cast<float>(size[k] / features::kSizeScale);
      f[features::kVisibility] = o;
    }
  }
}

}  // namespace

vehicle::CameraFeatures SimulatedBackbone::run_camera(const RenderedFrame& input, const RenderedCamera& view) const {
  const config::NoiseModel& noise = model_.noise();
  const geometry::PinholeCamera& cam = view.camera;
  const sampling::FeatureGridShape shape = sampling::feature_grid_for(cam.width, cam.height, stride());
  const geometry::Mat4 camera_T_world = geometry::inverse_rigid(view.world_T_camera);
  const Eigen::Matrix3d rotation = camera_T_world.topLeftCorner<3, 3>();

  // Per-actor cues: visibility, noisy centre, heading, miss decision.
  std::unordered_map<int32_t, ActorCue> cues;
  const cv::Mat& ids = view.buffers->instance;
  for (int y = 0; y < ids.rows; ++y) {
    const int32_t* row = ids.ptr<int32_t>(y);
    for (int x = 0; x < ids.cols; ++x) {
      if (row[x] > sim::kNoInstance && row[x] < sim::kBuildingInstanceBase) ++cues[row[x]].visible_pixels;
    }
  }
  for (const sim::ActorBox& actor : *input.actors) {
    const auto it = cues.find(sim::actor_instance(actor.id));
    if (it == cues.end()) continue;
    ActorCue& cue = it->second;
    sim::Rng rng(noise.seed(), stream_of(input.vehicle_id, input.frame_id, view.camera_id, actor.id));
    cue.actor = &actor;
    const Eigen::Vector3d center = (camera_T_world * actor.center.homogeneous()).head<3>();
    const double range = center.norm();
    const double sigma = noise.depth_sigma_base_m() + noise.depth_sigma_per_m() * range;
    cue.center_cam = center * (1.0 + gaussian(rng) * sigma / std::max(range, 1e-3));
    cue.heading_cam = rotation * Eigen::Vector3d(std::cos(actor.yaw), std::sin(actor.yaw), 0);
    cue.outline_pixels = outline_area(actor, cam, camera_T_world);
    const double feature_pixels = cue.visible_pixels / double(stride() * stride());
    const double fraction = cue.outline_pixels > 0 ? cue.visible_pixels / cue.outline_pixels : 1.0;
    cue.missed = (feature_pixels < noise.min_visible_feature_pixels() && rng.chance(noise.miss_probability_small())) ||
                 (fraction < noise.min_visible_fraction() && rng.chance(noise.miss_probability_hidden()));
  }

  vehicle::CameraFeatures out;
  out.camera_id = view.camera_id;
  out.name = view.name;
  out.camera = cam;
  out.stride = stride();
  out.map = sampling::FeatureMap(features::kSemanticChannels, shape.height, shape.width);
  out.embedding = model_.embedding;
  out.map_projection = model_.projected_embedding;
  for (int fy = 0; fy < shape.height; ++fy) {
    for (int fx = 0; fx < shape.width; ++fx) {
      const int x0 = fx * stride(), y0 = fy * stride();
      const int x1 = std::min(x0 + stride(), cam.width), y1 = std::min(y0 + stride(), cam.height);
      std::array<std::pair<int32_t, int>, 8> counts{};  // the few instances a block holds
      int distinct = 0, pixels = 0;
      double depth_sum = 0;
      for (int y = y0; y < y1; ++y) {
        const int32_t* id_row = ids.ptr<int32_t>(y);
        const float* depth_row = view.buffers->depth.ptr<float>(y);
        for (int x = x0; x < x1; ++x, ++pixels) {
          depth_sum += std::min(depth_row[x], features::kMaxSurfaceDepth);
          const int32_t id = id_row[x];
          if (id <= sim::kNoInstance || id >= sim::kBuildingInstanceBase) continue;
          int k = 0;
          while (k < distinct && counts[k].first != id) ++k;
          if (k == distinct && distinct < 8) counts[distinct++] = {id, 0};
          if (k < 8) ++counts[k].second;
        }
      }
      float* f = out.map.pixel(fx, fy);
      f[features::kSurfaceDepth] = static_cast<float>(depth_sum / pixels / features::kDepthScale);
      f[features::kBias] = 1.f;
      const auto best = std::max_element(counts.begin(), counts.begin() + distinct,
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
      if (distinct == 0) continue;
      const ActorCue& cue = cues[best->first];
      if (cue.actor == nullptr || cue.missed) continue;
      const float o = static_cast<float>(best->second) / pixels;
      const sim::ActorBox& a = *cue.actor;
      f[static_cast<int>(a.actor_class)] = o;
      for (int k = 0; k < 3; ++k) {
        f[features::kCenterX + k] = o * static_cast<float>(cue.center_cam[k] / features::kPositionScale);
        f[features::kHeadingX + k] = o * static_cast<float>(cue.heading_cam[k]);
        f[features::kLength + k] = o * static_cast<float>(a.size[k] / features::kSizeScale);
      }
      const double fraction = cue.outline_pixels > 0 ? std::min(1.0, cue.visible_pixels / cue.outline_pixels) : 1.0;
      f[features::kVisibility] = o * static_cast<float>(fraction);
    }
  }
  sim::Rng rng(noise.seed(), stream_of(input.vehicle_id, input.frame_id, view.camera_id, ~0ull));
  for (int n = poisson(rng, noise.false_positives_per_camera()); n > 0; --n) add_false_positive(rng, view, out.map);
  const float spread = static_cast<float>(noise.feature_sigma() * std::sqrt(3.0));  // uniform with that sigma
  if (spread > 0) {
    for (std::size_t i = 0; i < out.map.data.size(); ++i) {
      if (i % features::kSemanticChannels != features::kBias) out.map.data[i] += spread * static_cast<float>(2 * rng.unit() - 1);
    }
  }
  return out;
}

Result<std::vector<vehicle::CameraFeatures>> SimulatedBackbone::run(const RenderedFrame& input) const {
  if (input.actors == nullptr) return Status::invalid_argument("the simulated backbone needs the ground truth");
  std::vector<vehicle::CameraFeatures> out;
  out.reserve(input.views.size());
  for (const RenderedCamera& view : input.views) {
    if (view.buffers == nullptr || view.buffers->instance.empty()) {
      return Status::invalid_argument("camera " + std::to_string(view.camera_id) + " has no render buffers");
    }
    out.push_back(run_camera(input, view));
  }
  return out;
}

}  // namespace actformer::sim
