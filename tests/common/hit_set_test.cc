// Frustum-rasterized R_hit equals brute force on 1,000 random rigs (random
// poses, FOVs 30-120 degrees, BEV sizes 50x50 to 200x200) and tests no more
// cells than the exact frustum implies (plus its margin); both agree with
// hand-computed cases.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "common/geometry/hit_set.h"
#include "tests/support/random_rig.h"

namespace actformer::geometry {
namespace {

// The cells the raster may test, from the exact frustum: per grid row, on
// the line through its cell centres at each pillar height, the interval of
// x where a point projects validly (depth > kMinDepth, 0 < u < width,
// 0 < v < height; each linear in x once multiplied by the depth), as cells,
// widened by the raster's one-cell margin and one more for its slack.
std::size_t cells_the_frustum_implies(const BevGridSpec& grid, const CameraProjector& projector) {
  const Mat4& m = projector.camera_T_ego();
  const PinholeCamera& cam = projector.camera();
  std::size_t total = 0;
  for (int row = 0; row < grid.rows; ++row) {
    const double y = grid.cell_center_y(row);
    int first = grid.cols, last = -1;
    for (int ref = 0; ref < grid.n_ref; ++ref) {
      const double z = grid.pillar_height(ref);
      // Camera coordinates along the line: c(x) = slope * x + offset.
      const Eigen::Vector3d slope = m.block<3, 1>(0, 0), offset = m.block<3, 1>(0, 1) * y + m.block<3, 1>(0, 2) * z + m.block<3, 1>(0, 3);
      // Each condition as  k * x + c > 0.
      const std::array<std::pair<double, double>, 5> conditions = {{
          {slope.z(), offset.z() - kMinDepth},
          {cam.fx * slope.x() + cam.cx * slope.z(), cam.fx * offset.x() + cam.cx * offset.z()},
          {(cam.width - cam.cx) * slope.z() - cam.fx * slope.x(), (cam.width - cam.cx) * offset.z() - cam.fx * offset.x()},
          {cam.fy * slope.y() + cam.cy * slope.z(), cam.fy * offset.y() + cam.cy * offset.z()},
          {(cam.height - cam.cy) * slope.z() - cam.fy * slope.y(), (cam.height - cam.cy) * offset.z() - cam.fy * offset.y()},
      }};
      double lo = grid.cell_center_x(0), hi = grid.cell_center_x(grid.cols - 1);
      for (const auto& [k, c] : conditions) {
        if (k > 0) lo = std::max(lo, -c / k);
        else if (k < 0) hi = std::min(hi, -c / k);
        else if (c <= 0) hi = lo - 1;
      }
      if (!(lo <= hi)) continue;
      first = std::min(first, std::max(0, static_cast<int>(std::floor((lo - grid.x_min) / grid.dx() - 0.5)) - 2));
      last = std::max(last, std::min(grid.cols - 1, static_cast<int>(std::ceil((hi - grid.x_min) / grid.dx() - 0.5)) + 2));
    }
    if (last >= first) total += static_cast<std::size_t>(last - first + 1);
  }
  return total;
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
    auto footprint = compute_camera_hits_projecting_footprint(grid, *projector);
    ASSERT_TRUE(footprint.is_ok() && *footprint == *brute) << "rig " << i;
    ASSERT_LE(fast->cells_tested, footprint->cells_tested) << "rig " << i;
    ASSERT_LE(fast->cells_tested, cells_the_frustum_implies(grid, *projector))
        << "rig " << i << ": the raster tests cells beyond the frustum";
    nonempty += !brute->cells.empty();
    tested += fast->cells_tested;
    total += brute->cells_tested;
  }
  EXPECT_GT(nonempty, 400u) << "too few rigs see the grid to prove anything";
  EXPECT_LT(tested, total / 2) << "the raster should skip most cells";
}

// A camera whose side planes run through cell centres (half-FOV 45 degrees
// on a symmetric grid: |y| = x), the principal point moved 1e-9 px so the
// points on one edge project just inside the image (u = 1e-9) and those on
// the other just outside: intervals cannot decide them, they must be
// projected, and the result still equals brute force.
TEST(HitSet, PointsOnAFrustumEdgeAreProjected) {
  PinholeCamera cam;
  cam.width = cam.height = 200;
  cam.fx = cam.fy = 100;
  cam.cx = 100 + 1e-9;
  cam.cy = 100;
  cam.vehicle_T_camera = camera_mount({0, 0, 1.5}, 0.0);
  BevGridSpec grid;
  grid.rows = grid.cols = 50;
  auto projector = CameraProjector::create(cam, Mat4::Identity(), Mat4::Identity());
  ASSERT_TRUE(projector.is_ok());
  auto fast = compute_camera_hits(grid, *projector);
  auto brute = compute_camera_hits_brute_force(grid, *projector);
  ASSERT_TRUE(fast.is_ok() && brute.is_ok());
  EXPECT_EQ(*fast, *brute);
  EXPECT_GE(fast->cells_tested, 25u) << "the diagonal cells sit on an edge and must be projected";
  EXPECT_LT(fast->cells_tested, brute->cells.size() / 4);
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
