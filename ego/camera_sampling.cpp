#include "ego/camera_sampling.h"

#include <Eigen/Core>

#include "common/features/object_frame.h"
#include "common/features/semantic_layout.h"
#include "common/sampling/bilinear_sampler.h"
#include "common/sampling/pillar_samples.h"

namespace actformer::ego {

std::optional<CameraSamples> sample_camera(const geometry::BevGridSpec& grid, const vehicle::CameraFeatures& cam,
                                           const geometry::Mat4& world_T_vehicle, const geometry::Mat4& world_T_ego,
                                           const std::vector<uint32_t>& cells, const std::vector<uint8_t>& ref_valid,
                                           const features::FeatureModel& model, int car) {
  auto projector = geometry::CameraProjector::create(cam.camera, world_T_vehicle, world_T_ego);
  auto sampler = sampling::BilinearSampler::create(cam.map.view(), cam.stride);
  if (!projector.is_ok() || !sampler.is_ok() || cells.empty()) return std::nullopt;
  const bool semantic = cam.map.channels == features::kSemanticChannels;
  if (!semantic && (cam.embedding || cam.map.channels != model.channels())) return std::nullopt;  // neither semantic nor the model's
  const sampling::PillarSamples points = sampling::project_pillars(grid, *projector, cells);
  CameraSamples samples{car, geometry::inverse_rigid(projector->camera_T_ego()), cells, std::vector<float>(cells.size(), 1.f), ref_valid, {}};
  samples.semantic.resize(points.points.size() * features::kSemanticChannels);
  // Semantic maps are sampled in place; a network's maps into a scratch
  // point that the model's decoder turns into semantic channels.
  std::vector<float> point(semantic ? 0 : static_cast<std::size_t>(cam.map.channels));
  for (std::size_t p = 0; p < points.points.size(); ++p) {
    float* out_point = &samples.semantic[p * features::kSemanticChannels];
    sampler->sample(points.points[p].x(), points.points[p].y(), semantic ? out_point : point.data());
    if (!semantic) {
      Eigen::Map<Eigen::VectorXf>(out_point, features::kSemanticChannels) =
          model.basis->transpose() * Eigen::Map<const Eigen::VectorXf>(point.data(), cam.map.channels);
    }
  }
  if (!semantic) to_camera_frame(model, cam.camera, points.points, samples);
  return samples;
}

void to_camera_frame(const features::FeatureModel& model, const geometry::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& points,
                     CameraSamples& samples) {
  features::to_camera_frame(model.config.object_frame(), camera, points, samples.semantic);
  samples.axial_heading = model.config.object_frame() == config::OBJECT_FRAME_RAY;
}

}  // namespace actformer::ego
