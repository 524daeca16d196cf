#pragma once
// The selector's supervision: a distilled oracle of which (cell, partner
// camera) pairs add evidence the ego lacks (README "Learned selection").
//
// Each cell gets a target from the ground truth: the class and centre of
// the object whose footprint covers the cell centre, or whose centre lies
// in the cell (small objects), or "empty". A fused cell's error against its
// target is the squared objectness error summed over classes plus, on
// object cells, the centre error in cells (capped at 1) weighted by the
// cell's objectness, so a view that localises a seen object better also
// counts. The gain of a pair is the error of the ego's own fused cell minus
// the error after fusing that camera's samples of the cell with the ego's
// own (the ego's fusion rule, I = 1): positive where the partner's view
// moves the cell toward the truth (an object the ego misses or sees far, a
// false alarm the partner sees empty), about 0 where the ego already knows.

#include <vector>

#include <Eigen/Core>

#include "ego/bev_box.h"
#include "ego/psa_fusion.h"

namespace actformer::training {

struct CellTarget {
  int object_class = -1;  // features::kObj* index; -1: empty
  Eigen::Vector2f center = Eigen::Vector2f::Zero();  // ego frame, metres
};

// One target per cell of the grid; where objects overlap the nearer centre wins.
std::vector<CellTarget> cell_targets(const geometry::BevGridSpec& grid, const std::vector<ego::GroundTruthBox>& truth);

// How wrong `cell` is about `target` (see above); cell_size_m scales the centre error.
float cell_error(const ego::FusedCell& cell, const CellTarget& target, float cell_size_m);

// error(own[cell]) - error(with[cell]) for each of `cells`.
std::vector<float> pair_gains(const std::vector<ego::FusedCell>& own, const std::vector<ego::FusedCell>& with,
                              const std::vector<CellTarget>& targets, const std::vector<uint32_t>& cells, float cell_size_m);

}  // namespace actformer::training
