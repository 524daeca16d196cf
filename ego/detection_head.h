#pragma once
// An analytic detection head on the fused BEV map (score = 1 - exp(-total
// objectness), so evidence summed over cars ranks but stays in (0, 1)): cells whose total
// objectness is a local maximum (3 x 3) above `min_score` become boxes with
// the cell's fused class, centre, heading and size; overlapping boxes of one
// class are suppressed by BEV rotated IoU (non-maximum suppression).

#include <vector>

#include "ego/psa_fusion.h"
#include "ego/bev_box.h"

namespace actformer::ego {

struct HeadOptions {
  float min_score = 0.2f;
  float nms_iou = 0.1f;
};

std::vector<BevBox> detect(const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused,
                           const HeadOptions& options = {});

}  // namespace actformer::ego
