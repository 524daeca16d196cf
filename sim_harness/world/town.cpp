#include "sim_harness/world/town.h"

#include <cmath>
#include <map>

#include <Eigen/Dense>

#include "sim_harness/world/rng.h"

namespace actformer::sim {
namespace {

using Vec2 = Eigen::Vector2d;

Vec2 right_of(const Vec2& d) { return {d.y(), -d.x()}; }

// Samples a quadratic Bezier from a to b with control point c.
Polyline bezier(const Vec2& a, const Vec2& c, const Vec2& b, int samples = 10) {
  std::vector<Vec2> points;
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    points.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * c + t * t * b);
  }
  return Polyline(std::move(points));
}

// A connector from the end of one lane to the start of the next: straight,
// a turn (control point where the two lane lines meet), or a U-turn.
Polyline connector(const Vec2& from, const Vec2& from_dir, const Vec2& to, const Vec2& to_dir) {
  const double cross = from_dir.x() * to_dir.y() - from_dir.y() * to_dir.x();
  if (std::abs(cross) < 1e-9) {
    if (from_dir.dot(to_dir) > 0) return Polyline({from, to});
    const double reach = 0.5 * (to - from).norm() + 2.0;  // U-turn: a rounded hairpin
    return bezier(from, 0.5 * (from + to) + reach * from_dir, to);
  }
  // from + t * from_dir = to - u * to_dir
  Eigen::Matrix2d m;
  m << from_dir, to_dir;
  const Vec2 tu = m.colPivHouseholderQr().solve(to - from);
  return bezier(from, from + tu.x() * from_dir, to);
}

GroundPatch rect(const Vec2& lo, const Vec2& hi, Surface surface) {
  return {{Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())}, surface};
}

// A strip of `half_width` on both sides of segment a-b.
GroundPatch strip(const Vec2& a, const Vec2& b, double half_width, Surface surface) {
  const Vec2 r = right_of((b - a).normalized()) * half_width;
  return {{a + r, b + r, b - r, a - r}, surface};
}

void add_buildings_in(const Vec2& lo, const Vec2& hi, const config::Town& c, Rng& rng, Town& town) {
  const int lots = c.lots_per_side();
  const Vec2 lot = (hi - lo) / lots;
  for (int i = 0; i < lots; ++i) {
    for (int j = 0; j < lots; ++j) {
      if (!rng.chance(c.building_fill())) continue;
      const Vec2 lot_lo = lo + Vec2(i * lot.x(), j * lot.y());
      const Vec2 inset(rng.uniform(0.5, 0.12 * lot.x() + 0.5), rng.uniform(0.5, 0.12 * lot.y() + 0.5));
      const Vec2 size = lot - 2 * inset;
      town.buildings.push_back({lot_lo + 0.5 * lot, size, rng.uniform(c.building_height_min_m(), c.building_height_max_m())});
    }
  }
}

// Directed graph helper: paths joined where one ends and the next starts.
void link_by_endpoints(std::vector<Path>& paths, const std::map<std::pair<int, int>, std::vector<int>>& starts_at,
                       const std::vector<std::pair<int, int>>& end_node) {
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto it = starts_at.find(end_node[i]);
    if (it != starts_at.end()) paths[i].successors = it->second;
  }
}

void build_grid(const config::Town& c, Rng& rng, Town& town) {
  const int nx = c.blocks_x() + 1, ny = c.blocks_y() + 1;
  const double b = c.block_size_m(), lane_w = c.lane_width_m();
  const int lanes = c.lanes_per_direction();
  const double half_road = lanes * lane_w, sidewalk = c.sidewalk_width_m();
  auto node = [&](int i, int j) { return Vec2(i * b, j * b); };
  town.min_corner = Vec2(-half_road, -half_road);
  town.max_corner = Vec2(c.blocks_x() * b + half_road, c.blocks_y() * b + half_road);

  // Ground: grass everywhere, block lots, roads, sidewalks.
  town.ground.push_back(rect(town.min_corner - Vec2(300, 300), town.max_corner + Vec2(300, 300), Surface::kGrass));
  for (int i = 0; i + 1 < nx; ++i) {
    for (int j = 0; j + 1 < ny; ++j) {
      const Vec2 lo = node(i, j) + Vec2(half_road, half_road), hi = node(i + 1, j + 1) - Vec2(half_road, half_road);
      town.ground.push_back(rect(lo, hi, Surface::kSidewalk));
      const Vec2 inner_lo = lo + Vec2(sidewalk, sidewalk), inner_hi = hi - Vec2(sidewalk, sidewalk);
      town.ground.push_back(rect(inner_lo, inner_hi, Surface::kLot));
      const Vec2 setback(c.building_setback_m(), c.building_setback_m());
      add_buildings_in(inner_lo + setback, inner_hi - setback, c, rng, town);
    }
  }
  for (int j = 0; j < ny; ++j) town.ground.push_back(strip(node(0, j), node(nx - 1, j), half_road, Surface::kRoad));
  for (int i = 0; i < nx; ++i) town.ground.push_back(strip(node(i, 0), node(i, ny - 1), half_road, Surface::kRoad));

  // Drive lanes on every directed road segment, then connectors at nodes.
  struct SegmentLane {
    int path;
    int from_i, from_j, to_i, to_j, lane;
    Vec2 dir;
  };
  std::vector<SegmentLane> segment_lanes;
  const int steps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (const auto& step : steps) {
        const int ti = i + step[0], tj = j + step[1];
        if (ti < 0 || tj < 0 || ti >= nx || tj >= ny) continue;
        const Vec2 dir = (node(ti, tj) - node(i, j)).normalized();
        for (int k = 0; k < lanes; ++k) {
          const Vec2 offset = right_of(dir) * ((k + 0.5) * lane_w);
          const Vec2 start = node(i, j) + dir * half_road + offset, end = node(ti, tj) - dir * half_road + offset;
          segment_lanes.push_back({static_cast<int>(town.drive.size()), i, j, ti, tj, k, dir});
          town.drive.push_back({PathKind::kDriveLane, Polyline({start, end}), {}});
        }
      }
    }
  }
  for (const SegmentLane& in : segment_lanes) {
    for (const SegmentLane& out : segment_lanes) {
      const bool joins = out.from_i == in.to_i && out.from_j == in.to_j && out.lane == in.lane;
      const bool u_turn = out.to_i == in.from_i && out.to_j == in.from_j;
      if (!joins || u_turn) continue;
      const Vec2 from = town.drive[in.path].line.points().back(), to = town.drive[out.path].line.points().front();
      town.drive[in.path].successors.push_back(static_cast<int>(town.drive.size()));
      town.drive.push_back({PathKind::kConnector, connector(from, in.dir, to, out.dir), {out.path}});
    }
  }

  // Walkways: each block's sidewalk loop (both directions), crossings
  // between facing corners of neighbouring blocks.
  const double walk_inset = half_road + 0.5 * sidewalk;
  std::map<std::pair<int, int>, std::vector<int>> starts_at;  // corner key -> walk paths starting there
  std::vector<std::pair<int, int>> end_node;
  // Corner key: node index * 4 + quadrant (which block around the node).
  auto corner_key = [&](int i, int j, int qx, int qy) { return std::pair<int, int>{i * ny + j, qx * 2 + qy}; };
  auto corner_point = [&](int i, int j, int qx, int qy) -> Vec2 {
    return node(i, j) + Vec2(qx ? walk_inset : -walk_inset, qy ? walk_inset : -walk_inset);
  };
  auto add_walk = [&](PathKind kind, std::pair<int, int> from_key, Vec2 from, std::pair<int, int> to_key, Vec2 to) {
    starts_at[from_key].push_back(static_cast<int>(town.walk.size()));
    end_node.push_back(to_key);
    town.walk.push_back({kind, Polyline({from, to}), {}});
  };
  for (int i = 0; i + 1 < nx; ++i) {
    for (int j = 0; j + 1 < ny; ++j) {
      // Block (i, j)'s corners, counter-clockwise: at node (i,j) quadrant (1,1), etc.
      const std::array<std::array<int, 4>, 4> corners = {
          {{i, j, 1, 1}, {i + 1, j, 0, 1}, {i + 1, j + 1, 0, 0}, {i, j + 1, 1, 0}}};
      for (int k = 0; k < 4; ++k) {
        const auto& a = corners[k];
        const auto& z = corners[(k + 1) % 4];
        const auto ka = corner_key(a[0], a[1], a[2], a[3]), kz = corner_key(z[0], z[1], z[2], z[3]);
        const Vec2 pa = corner_point(a[0], a[1], a[2], a[3]), pz = corner_point(z[0], z[1], z[2], z[3]);
        add_walk(PathKind::kSidewalk, ka, pa, kz, pz);
        add_walk(PathKind::kSidewalk, kz, pz, ka, pa);
      }
    }
  }
  // Crossings: around each node, between quadrants that are both block corners.
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      auto is_corner = [&](int qx, int qy) {
        const int bi = qx ? i : i - 1, bj = qy ? j : j - 1;
        return bi >= 0 && bj >= 0 && bi + 1 < nx && bj + 1 < ny;
      };
      const int pairs[4][4] = {{0, 0, 1, 0}, {1, 0, 1, 1}, {1, 1, 0, 1}, {0, 1, 0, 0}};
      for (const auto& p : pairs) {
        if (!is_corner(p[0], p[1]) || !is_corner(p[2], p[3])) continue;
        const auto ka = corner_key(i, j, p[0], p[1]), kb = corner_key(i, j, p[2], p[3]);
        const Vec2 pa = corner_point(i, j, p[0], p[1]), pb = corner_point(i, j, p[2], p[3]);
        add_walk(PathKind::kCrossing, ka, pa, kb, pb);
        add_walk(PathKind::kCrossing, kb, pb, ka, pa);
      }
    }
  }
  link_by_endpoints(town.walk, starts_at, end_node);
  // No U-turns on walkways: drop the successor that walks straight back.
  for (Path& path : town.walk) {
    std::erase_if(path.successors, [&](int s) {
      return (town.walk[s].line.points().back() - path.line.points().front()).norm() < 1e-6;
    });
  }
}

void build_highway(const config::Town& c, Rng& rng, Town& town) {
  const double length = c.highway_length_m(), lane_w = c.lane_width_m();
  const int lanes = c.lanes_per_direction();
  const double half_road = lanes * lane_w;
  const double merge_x = c.ramp_merge_x_m(), ramp_start_x = merge_x - c.ramp_length_m();
  const double ramp_y = -(half_road + 28.0);
  town.min_corner = Vec2(0, ramp_y - 10);
  town.max_corner = Vec2(length, half_road + 10);

  town.ground.push_back(rect(Vec2(-300, -300), Vec2(length + 300, 300), Surface::kGrass));
  town.ground.push_back(strip(Vec2(0, 0), Vec2(length, 0), half_road, Surface::kRoad));
  const Vec2 ramp_a(ramp_start_x, ramp_y), ramp_b(merge_x - 40, ramp_y), merge(merge_x, -(half_road - 0.5 * lane_w));
  town.ground.push_back(strip(ramp_a, ramp_b, 0.5 * lane_w + 0.5, Surface::kRoad));
  town.ground.push_back(strip(ramp_b, merge, 0.5 * lane_w + 0.5, Surface::kRoad));

  // Eastbound lanes (y < 0), rightmost split at the merge point; westbound (y > 0).
  const Vec2 east(1, 0), west(-1, 0);
  std::vector<int> east_first, east_last, west_lanes;
  for (int k = 0; k < lanes; ++k) {
    const double y = -(k + 0.5) * lane_w;
    if (k == lanes - 1) {
      east_first.push_back(static_cast<int>(town.drive.size()));
      town.drive.push_back({PathKind::kDriveLane, Polyline({Vec2(0, y), Vec2(merge_x, y)}), {}});
      east_last.push_back(static_cast<int>(town.drive.size()));
      town.drive.push_back({PathKind::kDriveLane, Polyline({Vec2(merge_x, y), Vec2(length, y)}), {}});
      town.drive[east_first.back()].successors.push_back(east_last.back());
    } else {
      east_first.push_back(static_cast<int>(town.drive.size()));
      east_last.push_back(east_first.back());
      town.drive.push_back({PathKind::kDriveLane, Polyline({Vec2(0, y), Vec2(length, y)}), {}});
    }
    west_lanes.push_back(static_cast<int>(town.drive.size()));
    town.drive.push_back({PathKind::kDriveLane, Polyline({Vec2(length, -y), Vec2(0, -y)}), {}});
  }
  // U-turns at both ends make a loop.
  for (int k = 0; k < lanes; ++k) {
    const Path& e = town.drive[east_last[k]];
    const Path& w = town.drive[west_lanes[k]];
    const int to_west = static_cast<int>(town.drive.size());
    town.drive.push_back({PathKind::kConnector, connector(e.line.points().back(), east, w.line.points().front(), west),
                          {west_lanes[k]}});
    town.drive[east_last[k]].successors.push_back(to_west);
    const int to_east = static_cast<int>(town.drive.size());
    town.drive.push_back({PathKind::kConnector,
                          connector(w.line.points().back(), west, town.drive[east_first[k]].line.points().front(), east),
                          {east_first[k]}});
    town.drive[west_lanes[k]].successors.push_back(to_east);
  }
  // The ramp joins the rightmost eastbound lane after the merge point.
  town.drive.push_back({PathKind::kDriveLane, Polyline({ramp_a, ramp_b, merge}), {east_last[lanes - 1]}});

  // Buildings: a row between the ramp and the highway (hiding the merge),
  // and a row north of the highway.
  for (double x = ramp_start_x + 5; x + 18 < merge_x - 45; x += 24) {
    town.buildings.push_back({Vec2(x + 9, -(half_road + 14)), Vec2(18, 8), rng.uniform(c.building_height_min_m(), c.building_height_max_m())});
  }
  for (double x = 10; x + 20 < length; x += 30) {
    if (!rng.chance(c.building_fill())) continue;
    town.buildings.push_back({Vec2(x + 10, half_road + 22), Vec2(20, 14), rng.uniform(c.building_height_min_m(), c.building_height_max_m())});
  }
  // Pedestrians walk a path along the north side.
  town.walk.push_back({PathKind::kSidewalk, Polyline({Vec2(0, half_road + 4), Vec2(length, half_road + 4)}), {1}});
  town.walk.push_back({PathKind::kSidewalk, Polyline({Vec2(length, half_road + 4), Vec2(0, half_road + 4)}), {0}});
  town.ground.push_back(strip(Vec2(0, half_road + 4), Vec2(length, half_road + 4), 1.5, Surface::kSidewalk));
}

}  // namespace

Town build_town(const config::Town& config, uint64_t seed) {
  Town town;
  Rng rng(seed, 0x70177);
  if (config.layout() == config::Town::HIGHWAY_MERGE) build_highway(config, rng, town);
  else build_grid(config, rng, town);
  return town;
}

}  // namespace actformer::sim
