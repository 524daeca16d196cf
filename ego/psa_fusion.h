#pragma once
// Pose-guided selective attention fusion (docs/ARCHITECTURE.md):
//   BEV(q) = sum_k 1/|R_kept,k(q)| sum_{i in R_kept,k(q)} I_ki sum_j Attn(q, F_ki(p_kij))
// The normaliser counts the cameras of car k whose samples for q were
// actually kept and fused, not the whole hit set (the reference code's
// normaliser ignores the selection).
//
// The sum over j is taken as the mean over the camera's valid points for the
// cell, so each car contributes at most 1. How cars combine (FusionRule):
//  - kSum: the fused objectness of a cell is the evidence summed over the
//    cars that see it: an object seen by several cars scores higher, views
//    that see nothing add nothing, and a duplicated car doubles a score.
//  - kEvidenceMean: the evidence divided by the cell's coverage (the summed
//    weight of the unoccluded samples that reached it, each car's weight
//    being its I) plus prior_weight. Each car's belief counts by its
//    confidence: a view that sees the cell empty lowers its score, a
//    duplicated car leaves it (nearly) as it was, and with prior_weight > 0
//    a cell seen by little is trusted less. A sample also counts by its
//    camera's range to the point, 1 / (1 + (range / confident_range_m)^2):
//    a far view resolves a cell coarsely, so its word (object or empty)
//    weighs less than a near one's.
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
  // The headings are axes (common/features/object_frame.h, OBJECT_FRAME_RAY):
  // each is turned to agree with what its cell has gathered before it is added.
  bool axial_heading = false;
};

struct FusedCell {
  std::array<float, features::kNumClasses> objectness{};
  Eigen::Vector2f center = Eigen::Vector2f::Zero();  // ego frame, metres
  Eigen::Vector2f heading = Eigen::Vector2f::Zero();
  Eigen::Vector3f size = Eigen::Vector3f::Zero();
  float weight = 0;  // coverage: normalised weight of the unoccluded samples that reached the cell

  float total_objectness() const;
};

enum class FusionRule { kSum, kEvidenceMean };

struct FusionOptions {
  // The defaults were chosen on the intersection (5 cars) and scale (10
  // cars) scenarios; README "Fusion" has the held-out check.
  FusionRule rule = FusionRule::kEvidenceMean;
  float prior_weight = 0.0f;        // kEvidenceMean: coverage of the "nothing seen" prior
  float confident_range_m = 15.0f;  // kEvidenceMean: range at which a sample counts half; <= 0: range does not matter
  float attention_sigma_m = 2.0f;
  double occlusion_margin_m = 3.0;
};

class PsaFusion {
 public:
  explicit PsaFusion(const geometry::BevGridSpec& grid, FusionOptions options = {}) : grid_(grid), options_(options) {}

  void add(CameraSamples samples) { cameras_.push_back(std::move(samples)); }
  // Fuses everything added; cells no sample reached have weight 0.
  std::vector<FusedCell> fuse() const;
  // |R_kept,k(q)| for each car k and cell q among the added cameras.
  std::vector<std::vector<int>> kept_counts() const;

 private:
  // How much a sample at this range from its camera counts (1 for kSum).
  float range_confidence(double range_m) const;

  geometry::BevGridSpec grid_;
  FusionOptions options_;
  std::vector<CameraSamples> cameras_;
};

}  // namespace actformer::ego
