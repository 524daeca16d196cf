#pragma once
// An analytic detection head on the fused BEV map (score = 1 - exp(-total
// objectness), so evidence summed over cars ranks but stays in (0, 1)): cells whose total
// objectness is a local maximum (3 x 3) above `min_score` become boxes with
// the cell's fused class, centre, heading and size; overlapping boxes of one
// class are suppressed by BEV rotated IoU (non-maximum suppression). A
// box's centre is the objectness-weighted mean of the decoded centres of the
// peak's 3 x 3 cells that lie within same_object_m of the peak's own (the
// cells that hold the same object); heading and size are the peak's.
// The ego is not an object of its own scene: a partner that sees the ego
// car puts evidence on the ego's own cells, so candidates whose centre
// lies within the ego's footprint (vehicle_footprint.h) are dropped before
// the suppression, and so are candidates centred outside the BEV range.

#include <vector>

#include "ego/psa_fusion.h"
#include "ego/bev_box.h"
#include "ego/vehicle_footprint.h"

namespace actformer::ego {

struct HeadOptions {
  float min_score = 0.2f;
  float nms_iou = 0.1f;
  float same_object_m = 1.0f;  // 0: the peak cell's centre alone
  VehicleFootprint own;  // the ego's (a side <= 0: none); the ego assumes every car's is the same
};

// Whether a box centred at `center` (ego frame) lies within the BEV range.
// A cell at the range's edge can gather a partner's view of an object
// beyond it; the ego reports only the range it covers.
bool within_range(const geometry::BevGridSpec& grid, const Eigen::Vector3f& center);

// Whether a box centred at `center` (ego frame) lies within the ego's own footprint.
bool within_own_footprint(const Eigen::Vector3f& center, const HeadOptions& options);

std::vector<BevBox> detect(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused,
                           const HeadOptions& options = {});

}  // namespace actformer::ego
