#pragma once
// Small builders tests share for what goes on the wire, written
// independently of the project's codecs so they can serve as oracles:
// the 50 x 50 BEV grid over +-51.2 m (z 0..3 m, 4 pillar points) and
// LEB128 varints as run-length masks use them.

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "common/geometry/bev_grid.h"

namespace actformer::testing {

inline geometry::BevGridSpec grid_50() {
  geometry::BevGridSpec grid;
  grid.rows = grid.cols = 50;
  grid.x_min = grid.y_min = -51.2;
  grid.x_max = grid.y_max = 51.2;
  return grid;
}

inline std::vector<uint8_t> varints(std::initializer_list<uint64_t> values) {
  std::vector<uint8_t> out;
  for (uint64_t v : values) {
    while (v >= 0x80) {
      out.push_back(static_cast<uint8_t>(v | 0x80));
      v >>= 7;
    }
    out.push_back(static_cast<uint8_t>(v));
  }
  return out;
}

}  // namespace actformer::testing
