#include "ego/selection.h"

#include <bit>
#include <cmath>

#include "common/features/feature_model.h"
#include "common/features/semantic_layout.h"
#include "common/sampling/bilinear_sampler.h"
#include "ego/psa_fusion.h"

namespace actformer::ego {

std::vector<uint8_t> ego_sees_well(const geometry::BevGridSpec& grid, const vehicle::FrameFeatures& own,
                                   double reliable_range_m, double occlusion_margin_m) {
  std::vector<uint8_t> seen(grid.num_cells(), 0);
  std::vector<float> sample(features::kSemanticChannels);
  for (const vehicle::CameraFeatures& cam : own.cameras) {
    auto projector = geometry::CameraProjector::create(cam.camera, own.world_T_vehicle, own.world_T_vehicle);
    auto sampler = sampling::BilinearSampler::create(cam.map.view(), cam.stride);
    if (!projector.is_ok() || !sampler.is_ok() || cam.map.channels != features::kSemanticChannels) continue;
    const auto hits = geometry::compute_camera_hits(grid, *projector);
    for (std::size_t i = 0; i < hits->cells.size(); ++i) {
      const uint32_t cell = hits->cells[i];
      if (seen[cell]) continue;
      for (int ref = 0; ref < grid.n_ref; ++ref) {
        if (!(hits->ref_valid[i] >> ref & 1)) continue;
        const geometry::ProjectedPoint p = projector->project(grid.pillar_point(static_cast<int>(cell), ref));
        if (p.depth > reliable_range_m) continue;
        sampler->sample(p.u, p.v, sample.data());
        if (sample[features::kSurfaceDepth] * features::kDepthScale >= p.depth - occlusion_margin_m) {
          seen[cell] = 1;
          break;
        }
      }
    }
  }
  return seen;
}

double prior_interest(double distance_m, double max_range_m) {
  // Linear down to kTail, then kTail * knee / d: continuous, strictly
  // decreasing, positive. (A floor at kTail once made every eps below it
  // keep the same pairs.)
  constexpr double kTail = 0.05;
  const double knee = (1.0 - kTail) * max_range_m;
  if (distance_m <= 0) return 1.0;
  return distance_m <= knee ? 1.0 - distance_m / max_range_m : kTail * knee / distance_m;
}

void GeometricPrior::score(const geometry::CameraProjector& projector, CameraSelection& sel) const {
  const Eigen::Vector3d camera_in_ego = -projector.camera_T_ego().topLeftCorner<3, 3>().transpose() *
                                        projector.camera_T_ego().topRightCorner<3, 1>();
  sel.scores.resize(sel.hits.cells.size());
  for (std::size_t i = 0; i < sel.hits.cells.size(); ++i) {
    const int cell = static_cast<int>(sel.hits.cells[i]);
    if (seen_well_[cell]) {
      sel.scores[i] = 0.f;
      continue;
    }
    const Eigen::Vector2d xy(grid_.cell_center_x(cell % grid_.cols), grid_.cell_center_y(cell / grid_.cols));
    const double distance = (xy - camera_in_ego.head<2>()).norm();
    sel.scores[i] = static_cast<float>(prior_interest(distance, max_range_m_));
  }
}

Eigen::MatrixXf own_semantic(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& own) {
  Eigen::MatrixXf semantic = Eigen::MatrixXf::Zero(features::kSemanticChannels, grid.num_cells());
  for (int q = 0; q < grid.num_cells(); ++q) {
    const FusedCell& c = own[q];
    for (int k = 0; k < features::kNumClasses; ++k) semantic(k, q) = c.objectness[k];
    semantic(features::kSurfaceDepth, q) = c.weight;
    semantic(features::kCenterX, q) = c.center.x() / features::kPositionScale;
    semantic(features::kCenterY, q) = c.center.y() / features::kPositionScale;
    semantic(features::kHeadingX, q) = c.heading.x();
    semantic(features::kHeadingY, q) = c.heading.y();
    for (int k = 0; k < 3; ++k) semantic(features::kLength + k, q) = c.size[k] / features::kSizeScale;
    semantic(features::kBias, q) = 1.f;
  }
  return semantic;
}

Eigen::MatrixXf bev_positional_encoding(const geometry::BevGridSpec& grid, Eigen::Index dim) {
  // sin/cos of the normalised cell centre at geometric frequencies, x in the first half, y in the second.
  Eigen::MatrixXf pos = Eigen::MatrixXf::Zero(dim, grid.num_cells());
  const Eigen::Index half = dim / 2;
  for (int q = 0; q < grid.num_cells(); ++q) {
    const double u = (grid.cell_center_x(q % grid.cols) - grid.x_min) / (grid.x_max - grid.x_min);
    const double v = (grid.cell_center_y(q / grid.cols) - grid.y_min) / (grid.y_max - grid.y_min);
    for (Eigen::Index i = 0; i + 1 < half; i += 2) {
      const double frequency = 2.0 * 3.14159265358979323846 * std::pow(64.0, double(i) / half);
      pos(i, q) = static_cast<float>(std::sin(frequency * u));
      pos(i + 1, q) = static_cast<float>(std::cos(frequency * u));
      pos(half + i, q) = static_cast<float>(std::sin(frequency * v));
      pos(half + i + 1, q) = static_cast<float>(std::cos(frequency * v));
    }
  }
  return pos;
}

const Eigen::MatrixXf& query_embedding() {
  static const Eigen::MatrixXf embedding = features::generated_embedding(256, 7);
  return embedding;
}

Eigen::MatrixXf query_features(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& own,
                               const Eigen::MatrixXf& embedding) {
  return embedding * own_semantic(grid, own) + bev_positional_encoding(grid, embedding.rows());
}

Eigen::Matrix4d ego_to_image(const geometry::CameraProjector& projector) {
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k.topLeftCorner<3, 3>() = projector.camera().intrinsics();
  return k * projector.camera_T_ego();
}

void MlpSelector::score(const geometry::CameraProjector& projector, CameraSelection& sel) const {
  const Eigen::VectorXf camera_terms = mlp_.camera_terms(mlp_.pose_embedding(ego_to_image(projector)));
  sel.scores.resize(sel.hits.cells.size());
  for (std::size_t i = 0; i < sel.hits.cells.size(); ++i) {
    const float logit = mlp_.pair_logit(query_terms_, sel.hits.cells[i], camera_terms);
    sel.scores[i] = logit > threshold_ ? 1.f / (1.f + std::exp(-logit)) : 0.f;
  }
}

CameraSelection score_camera(const geometry::BevGridSpec& grid, const PartnerCamera& camera, const geometry::Mat4& world_T_ego,
                             const Selector* selector, const VehicleFootprint& rides_on) {
  CameraSelection sel;
  sel.camera = camera;
  auto projector = geometry::CameraProjector::create(camera.camera, camera.world_T_vehicle, world_T_ego);
  if (!projector.is_ok()) return sel;
  sel.hits = *geometry::compute_camera_hits(grid, *projector);
  drop_cells_under(grid, geometry::inverse_rigid(camera.world_T_vehicle) * world_T_ego, rides_on, sel.hits);
  if (selector != nullptr) {
    selector->score(*projector, sel);
  } else {
    sel.scores.assign(sel.hits.cells.size(), 1.f);
  }
  return sel;
}

void keep_best_per_cell(std::vector<CameraSelection>& selections, int k, int num_cells) {
  struct Candidate {
    float score;
    std::size_t selection, hit;
  };
  std::vector<std::vector<Candidate>> by_cell(num_cells);
  for (std::size_t s = 0; s < selections.size(); ++s) {
    for (std::size_t i = 0; i < selections[s].hits.cells.size(); ++i) {
      if (selections[s].scores[i] > 0) by_cell[selections[s].hits.cells[i]].push_back({selections[s].scores[i], s, i});
    }
  }
  for (auto& candidates : by_cell) {
    if (static_cast<int>(candidates.size()) <= k) continue;
    std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    for (std::size_t j = static_cast<std::size_t>(k); j < candidates.size(); ++j) {
      selections[candidates[j].selection].scores[candidates[j].hit] = 0.f;
    }
  }
}

void apply_threshold(CameraSelection& sel, double eps) {
  sel.kept_cells.clear();
  sel.kept_scores.clear();
  sel.kept_ref_valid.clear();
  for (std::size_t i = 0; i < sel.hits.cells.size(); ++i) {
    if (eps > 0 && !(sel.scores[i] > eps)) continue;
    sel.kept_cells.push_back(sel.hits.cells[i]);
    sel.kept_scores.push_back(sel.scores[i]);
    sel.kept_ref_valid.push_back(sel.hits.ref_valid[i]);
  }
}

}  // namespace actformer::ego
