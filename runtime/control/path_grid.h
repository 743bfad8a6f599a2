// Walking around furniture (beyond the paper, docs/animation.md §5): A* on the host's floor
// occupancy grid, obstacles grown by the body's radius, then shortened to the corners that
// line of sight needs. Runs once per roam_character_interact, not per frame (it allocates).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "common/status.h"
#include "math/types.h"

namespace roam::control {

struct OccupancyGrid {
  float origin_x = 0.0f, origin_z = 0.0f, cell_size = 0.1f;
  int width = 0, depth = 0;
  std::span<const uint8_t> cells;  // width * depth, nonzero = blocked; index = k * width + i
};

inline constexpr float kBodyRadius = 0.25f;  // m kept free around the walking character

// Waypoints from `start` to `goal` (floor points; the last is `goal` itself). The start and
// the goal are allowed to lie in or next to blocked cells (a character next to a sofa, the
// approach point in front of it). ROAM_ERROR_INVALID_ARGUMENT when no path exists.
Status FindPath(const OccupancyGrid& grid, const math::Vec3& start, const math::Vec3& goal, std::vector<math::Vec3>* path);

}  // namespace roam::control
