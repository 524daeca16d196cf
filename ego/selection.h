#pragma once
// Active selection over the partner cameras (docs/CONVENTIONS.md, docs/ARCHITECTURE.md): R_hit
// by frustum rasterization, an interest score I per (cell, camera) pair of
// R_hit only, and the kept pairs (I > eps). Two selectors:
//   MlpSelector (the default, with the shipped weights): ActFormer's head
//     (ActiveMlp) on the ego's query features and the pose embedding of
//     each camera's ego-to-image matrix (trained by training/).
//   GeometricPrior (--selector prior): a partner camera
//     is asked about a cell only where the ego does not see the cell well
//     (outside its cameras, beyond reliable_range_m, or behind an occluder
//     according to its own depth features) and the partner camera sees it;
//     I falls off with the partner camera's distance to the cell
//     (prior_interest), over all of (0, 1], so every eps means something.

#include <memory>
#include <vector>

#include "common/vehicle/camera_features.h"
#include "common/geometry/hit_set.h"
#include "common/selection/active_mlp.h"
#include "ego/psa_fusion.h"
#include "ego/vehicle_footprint.h"

namespace actformer::ego {

struct PartnerCamera {
  int car = 0;  // index among the cars of this frame (0 = ego)
  uint32_t agent_id = 0;
  uint32_t camera_id = 0;
  geometry::PinholeCamera camera;
  geometry::Mat4 world_T_vehicle;
};

struct CameraSelection {
  PartnerCamera camera;
  geometry::CameraHits hits;
  std::vector<float> scores;         // I per hit cell
  std::vector<uint32_t> kept_cells;  // ascending
  std::vector<float> kept_scores;
  std::vector<uint8_t> kept_ref_valid;
};

class Selector {
 public:
  virtual ~Selector() = default;
  // I for every hit cell of the camera (sel.hits filled by the caller).
  virtual void score(const geometry::CameraProjector& projector, CameraSelection& sel) const = 0;
};

// The geometric prior's defaults: the ego trusts its own view up to this
// range (beyond it its own centre estimates are too coarse), and a sample
// whose surface lies this far in front of the pillar point sees an occluder.
inline constexpr double kDefaultReliableRangeM = 15;
inline constexpr double kPriorOcclusionMarginM = 2.0;

// What the ego's own cameras tell about each cell: seen well or not.
std::vector<uint8_t> ego_sees_well(const geometry::BevGridSpec& grid, const vehicle::FrameFeatures& own,
                                   double reliable_range_m, double occlusion_margin_m);

// The prior's interest at a distance: 1 - d / max_range down to 0.05 (at
// 0.95 max_range), then 0.05 * 0.95 max_range / d. Strictly decreasing in
// d, in (0, 1]; at the default eps 0.01 it keeps every pair within 4.75
// max_range, as the earlier floor of 0.05 did.
double prior_interest(double distance_m, double max_range_m);

class GeometricPrior final : public Selector {
 public:
  GeometricPrior(const geometry::BevGridSpec& grid, std::vector<uint8_t> seen_well, double max_range_m = 80.0)
      : grid_(grid), seen_well_(std::move(seen_well)), max_range_m_(max_range_m) {}
  void score(const geometry::CameraProjector& projector, CameraSelection& sel) const override;

 private:
  geometry::BevGridSpec grid_;
  std::vector<uint8_t> seen_well_;
  double max_range_m_;
};

class MlpSelector final : public Selector {
 public:
  // queries: query_dim x cells. Pairs whose logit is at or below
  // log(eps / (1 - eps)) score 0 without evaluating the sigmoid.
  MlpSelector(const selection::ActiveMlp& mlp, const Eigen::MatrixXf& queries, double eps)
      : MlpSelector(mlp, eps, mlp.query_terms(queries)) {}
  // From the head's query terms of the queries (QueryTermCache::terms).
  MlpSelector(const selection::ActiveMlp& mlp, double eps, Eigen::MatrixXf query_terms)
      : mlp_(mlp), query_terms_(std::move(query_terms)), threshold_(selection::logit_threshold(eps)) {}
  void score(const geometry::CameraProjector& projector, CameraSelection& sel) const override;

 private:
  const selection::ActiveMlp& mlp_;
  Eigen::MatrixXf query_terms_;
  float threshold_;
};

// The embedding of the ego's BEV queries (256 x kSemanticChannels, the
// default simulated model's: features::generated_embedding(256, 7)). It is
// the ego's own, fixed whatever backbone it or its partners run, because
// the selection head was trained on it.
const Eigen::MatrixXf& query_embedding();

// The ego's query features for the MLP selector (query_dim x cells): its own
// BEV state after its own cameras (the fused semantic cell, embedded with
// query_embedding()) plus a sinusoidal positional encoding of the
// cell centre, as the reference's `query + bev_pos`.
Eigen::MatrixXf query_features(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& own,
                               const Eigen::MatrixXf& embedding);
// Its two parts: the fused cells as semantic channels (kSemanticChannels x
// cells) and bev_pos (dim x cells); query_features = embedding * semantic + bev_pos.
Eigen::MatrixXf own_semantic(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& own);
Eigen::MatrixXf bev_positional_encoding(const geometry::BevGridSpec& grid, Eigen::Index dim);

// The head's query terms of query_features(grid, own, embedding), the fast
// way: they are linear in the query, so they equal (terms of the embedding)
// * semantic + (terms of bev_pos), and the second part is fixed for a grid.
// Made once per head, grid and embedding; a frame then costs one
// hidden x 16 by 16 x cells product instead of the 256-wide one and the
// positional encoding. Equal to mlp.query_terms(query_features(...)) up to
// float rounding.
class QueryTermCache {
 public:
  QueryTermCache(const selection::ActiveMlp& mlp, const geometry::BevGridSpec& grid, const Eigen::MatrixXf& embedding)
      : grid_(grid), of_semantic_(mlp.query_terms(embedding)), of_position_(mlp.query_terms(bev_positional_encoding(grid, embedding.rows()))) {}
  Eigen::MatrixXf terms(const std::vector<FusedCell>& own) const { return of_semantic_ * own_semantic(grid_, own) + of_position_; }

 private:
  geometry::BevGridSpec grid_;
  Eigen::MatrixXf of_semantic_, of_position_;
};

// The 4x4 ego-to-image matrix of a camera (intrinsics times camera_T_ego).
Eigen::Matrix4d ego_to_image(const geometry::CameraProjector& projector);

// Hits and scores of one camera (selector null: every hit scores 1). The
// hits leave out the cells under the camera's own car (`rides_on` placed at
// camera.world_T_vehicle; vehicle_footprint.h says why).
CameraSelection score_camera(const geometry::BevGridSpec& grid, const PartnerCamera& camera, const geometry::Mat4& world_T_ego,
                             const Selector* selector, const VehicleFootprint& rides_on);
// Per cell, zeroes the scores of all but the `k` best-scoring cameras
// (ties keep the earlier camera), so a cell is asked of at most k partners.
void keep_best_per_cell(std::vector<CameraSelection>& selections, int k, int num_cells);
// Fills the kept lists: pairs with score > eps (eps <= 0 keeps every hit).
void apply_threshold(CameraSelection& sel, double eps);

}  // namespace actformer::ego
