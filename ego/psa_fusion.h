#pragma once
// Pose-guided selective attention fusion (docs/ARCHITECTURE.md):
//   BEV(q) = sum_k 1/|R_kept,k(q)| sum_{i in R_kept,k(q)} I_ki sum_j Attn(q, F_ki(p_kij))
// The normaliser counts the cameras of car k whose samples for q were
// actually kept and fused, not the whole hit set (the reference code's
// normaliser ignores the selection).
//
// The sum over j is taken as the mean over the camera's valid points for the
// cell, so each car contributes at most 1 and the fused objectness of a cell
// is the evidence summed over the cars that see it: an object seen by several
// cars scores higher, and views that see nothing add nothing.
//
// Samples are the decoded semantic vectors of semantic_layout.h in the
// camera frame. Attn gates object evidence by how close the sample's
// decoded object centre lies to the query cell (Gaussian, sigma =
// attention_sigma_m), so evidence smeared along a viewing ray stays at the
// object. A sample without object evidence whose surface lies more than
// occlusion_margin_m in front of its pillar point sees an occluder, not the
// cell, and is left out entirely (otherwise every partner looking at a
// building facade would dilute the cell). Each fused cell holds, in the ego frame: objectness per class,
// the objectness-weighted centre, heading and size, and the total weight.

#include <vector>

#include <Eigen/Core>

#include "common/features/semantic_layout.h"
#include "common/geometry/bev_grid.h"
#include "common/geometry/rigid_transform.h"

namespace actformer::ego {

// One camera's samples for the cells it was asked about.
struct CameraSamples {
  int car = 0;                     // 0 = the ego's own cameras
  geometry::Mat4 ego_T_camera;
  std::vector<uint32_t> cells;     // kept cells (ascending)
  std::vector<float> scores;       // I per kept cell
  std::vector<uint8_t> ref_valid;  // per kept cell: valid pillar points (bit j)
  std::vector<float> semantic;     // valid points x kSemanticChannels, mask order
};

struct FusedCell {
  std::array<float, features::kNumClasses> objectness{};
  Eigen::Vector2f center = Eigen::Vector2f::Zero();  // ego frame, metres
  Eigen::Vector2f heading = Eigen::Vector2f::Zero();
  Eigen::Vector3f size = Eigen::Vector3f::Zero();
  float weight = 0;  // coverage: normalised weight of the unoccluded samples that reached the cell

  float total_objectness() const;
};

class PsaFusion {
 public:
  explicit PsaFusion(const geometry::BevGridSpec& grid, float attention_sigma_m = 2.0f, double occlusion_margin_m = 3.0)
      : grid_(grid), sigma_(attention_sigma_m), occlusion_margin_m_(occlusion_margin_m) {}

  void add(CameraSamples samples) { cameras_.push_back(std::move(samples)); }
  // Fuses everything added; cells no sample reached have weight 0.
  std::vector<FusedCell> fuse() const;
  // |R_kept,k(q)| for each car k and cell q among the added cameras.
  std::vector<std::vector<int>> kept_counts() const;

 private:
  geometry::BevGridSpec grid_;
  float sigma_;
  double occlusion_margin_m_;
  std::vector<CameraSamples> cameras_;
};

}  // namespace actformer::ego
