// Frustum-rasterized R_hit equals brute force on 1,000 random rigs (random
// poses, FOVs 30-120 degrees, BEV sizes 50x50 to 200x200) and tests no cell
// farther than two cells from where the exact frustum reaches; both agree
// with hand-computed cases.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/geometry/hit_set.h"
#include "tests/support/random_rig.h"

namespace actformer::geometry {
namespace {

// The cells the exact frustum reaches: any of a 3 x 3 lattice over the
// cell, at any pillar height, projects validly.
std::vector<uint8_t> cells_the_frustum_reaches(const BevGridSpec& grid, const CameraProjector& projector) {
  std::vector<uint8_t> reached(static_cast<std::size_t>(grid.num_cells()), 0);
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    const int row = cell / grid.cols, col = cell % grid.cols;
    for (int ref = 0; ref < grid.n_ref && !reached[cell]; ++ref) {
      for (int k = 0; k < 9 && !reached[cell]; ++k) {
        const double x = grid.x_min + (col + (k % 3) / 2.0) * grid.dx(), y = grid.y_min + (row + (k / 3) / 2.0) * grid.dy();
        reached[cell] = projector.project({x, y, grid.pillar_height(ref)}).valid;
      }
    }
  }
  return reached;
}

// The cells within Chebyshev distance `margin` of a marked one: a tight
// bound on what the raster may test (the raster's one-cell margin, plus one
// for a footprint sliver between lattice points).
std::size_t cells_near(const BevGridSpec& grid, const std::vector<uint8_t>& marked, int margin) {
  std::vector<uint8_t> near(marked.size(), 0);
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    if (!marked[cell]) continue;
    const int row = cell / grid.cols, col = cell % grid.cols;
    for (int r = std::max(0, row - margin); r <= std::min(grid.rows - 1, row + margin); ++r) {
      for (int c = std::max(0, col - margin); c <= std::min(grid.cols - 1, col + margin); ++c) near[r * grid.cols + c] = 1;
    }
  }
  return static_cast<std::size_t>(std::count(near.begin(), near.end(), 1));
}

TEST(HitSet, FrustumRasterEqualsBruteForceOnRandomRigs) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> grid_size(50, 200);
  std::uniform_int_distribution<int> n_ref(1, 8);
  std::size_t nonempty = 0, tested = 0, total = 0;
  for (int i = 0; i < 1000; ++i) {
    const testing::RandomRig rig = testing::make_random_rig(rng);
    BevGridSpec grid;
    grid.rows = grid_size(rng);
    grid.cols = grid_size(rng);
    grid.n_ref = n_ref(rng);
    auto projector = CameraProjector::create(rig.camera, rig.world_T_vehicle, rig.world_T_ego);
    ASSERT_TRUE(projector.is_ok());
    auto fast = compute_camera_hits(grid, *projector);
    auto brute = compute_camera_hits_brute_force(grid, *projector);
    ASSERT_TRUE(fast.is_ok() && brute.is_ok());
    ASSERT_EQ(fast->cells, brute->cells) << "rig " << i;
    ASSERT_EQ(fast->ref_valid, brute->ref_valid) << "rig " << i;
    ASSERT_LE(fast->cells_tested, cells_near(grid, cells_the_frustum_reaches(grid, *projector), 2))
        << "rig " << i << ": the raster tests cells far beyond the frustum";
    nonempty += !brute->cells.empty();
    tested += fast->cells_tested;
    total += brute->cells_tested;
  }
  EXPECT_GT(nonempty, 400u) << "too few rigs see the grid to prove anything";
  EXPECT_LT(tested, total / 2) << "the raster should skip most cells";
}

// Hand-computed: a camera 1.5 m above the ego origin, looking along +x,
// half-FOV atan(100 / 120) = 39.8 degrees. A cell is hit iff it is ahead
// and its bearing |atan(y / x)| is below that.
TEST(HitSet, HandComputedForwardCamera) {
  PinholeCamera cam;
  cam.width = 200;
  cam.height = 200;
  cam.fx = cam.fy = 120;
  cam.cx = cam.cy = 100;
  cam.vehicle_T_camera = camera_mount({0, 0, 1.5}, 0.0);
  BevGridSpec grid;
  grid.rows = grid.cols = 4;  // 25.6 m cells, centres at +-12.8, +-38.4
  grid.n_ref = 1;             // height 0.5: 1 m below the camera
  auto projector = CameraProjector::create(cam, Mat4::Identity(), Mat4::Identity());
  ASSERT_TRUE(projector.is_ok());
  auto hits = compute_camera_hits(grid, *projector);
  ASSERT_TRUE(hits.is_ok());
  // Column w=2 (x=12.8): y=+-12.8 is at 45 degrees, outside. Column w=3
  // (x=38.4): y=+-12.8 (rows 1, 2) is at 18.4 degrees, inside; y=+-38.4 is
  // at 45, outside. Vertically the 1 m drop is well inside the image.
  std::vector<uint32_t> expected = {1 * 4 + 3, 2 * 4 + 3};
  EXPECT_EQ(hits->cells, expected);
  EXPECT_EQ(hits->ref_valid, (std::vector<uint8_t>{1, 1}));
}

}  // namespace
}  // namespace actformer::geometry
