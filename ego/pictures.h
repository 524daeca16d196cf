#pragma once
// Pictures for a person: the interest scores of one partner's cameras over
// the ego's BEV grid (viridis, 0..1, as the paper's figure 4A; the maximum
// over the partner's cameras, 0 outside R_hit), and the fused BEV map
// (total objectness in grey) with predicted (red) and ground-truth (green;
// dark green when no connected vehicle sees it) boxes. Ego x points up.

#include <string>
#include <vector>

#include "ego/bev_box.h"
#include "ego/psa_fusion.h"
#include "ego/selection.h"

namespace actformer::ego {

bool write_interest_map(const std::string& path, const geometry::BevGridSpec& grid,
                        const std::vector<const CameraSelection*>& cameras);
bool write_fused_bev(const std::string& path, const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused,
                     const std::vector<BevBox>& boxes, const std::vector<GroundTruthBox>& truth);

}  // namespace actformer::ego
