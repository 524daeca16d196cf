#pragma once
// The static world of a scenario: a directed lane graph for vehicles, a
// walkway graph for pedestrians (sidewalks around blocks, crossings at the
// corners), buildings, and ground patches for the renderer. Built
// deterministically from the Town config and the seed. World frame: x east,
// y north, z up; traffic drives on the right.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "actformer/config/scenario.pb.h"
#include "sim_harness/world/polyline.h"

namespace actformer::sim {

enum class PathKind { kDriveLane, kConnector, kSidewalk, kCrossing };

// A directed path; actors reaching its end continue on one of `successors`.
struct Path {
  PathKind kind;
  Polyline line;
  std::vector<int> successors;
};

// An axis-aligned box standing on the ground.
struct Building {
  Eigen::Vector2d center;
  Eigen::Vector2d size;
  double height;
};

enum class Surface { kGrass, kLot, kRoad, kSidewalk };

// A convex ground quad (counter-clockwise seen from above). Patches are
// painted in order: later ones cover earlier ones.
struct GroundPatch {
  std::array<Eigen::Vector2d, 4> corners;
  Surface surface;
};

struct Town {
  std::vector<Path> drive;  // kDriveLane and kConnector
  std::vector<Path> walk;   // kSidewalk and kCrossing
  std::vector<Building> buildings;
  std::vector<GroundPatch> ground;
  Eigen::Vector2d min_corner, max_corner;  // extent of roads and blocks
};

Town build_town(const config::Town& config, uint64_t seed);

}  // namespace actformer::sim
