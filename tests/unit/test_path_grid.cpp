// Grid A* around furniture (runtime/control/path_grid.h).
#include <doctest/doctest.h>

#include <vector>

#include "control/path_grid.h"

namespace roam {
namespace {

using math::Vec3;

// A 4 x 4 m room (10 cm cells) with a 2 m wall across its middle, open on the +x side.
struct Room {
  std::vector<uint8_t> cells = std::vector<uint8_t>(40 * 40, 0);
  control::OccupancyGrid grid;
  Room() {
    for (int i = 0; i < 28; ++i) cells[20 * 40 + i] = 1;  // z = 0.0 .. 0.1, x = -2.0 .. 0.8
    grid.origin_x = -2.0f, grid.origin_z = -2.0f, grid.cell_size = 0.1f, grid.width = 40, grid.depth = 40;
    grid.cells = cells;
  }
};

// Whether the polyline start -> path keeps kBodyRadius - 1 cell away from every blocked cell.
bool Clear(const Room& room, const Vec3& start, const std::vector<Vec3>& path) {
  Vec3 a = start;
  for (const Vec3& b : path) {
    for (int s = 0; s <= 100; ++s) {
      const Vec3 p = a + (b - a) * (s / 100.0f);
      for (int k = 0; k < 40; ++k)
        for (int i = 0; i < 40; ++i) {
          if (!room.cells[k * 40 + i]) continue;
          const Vec3 c(-2.0f + (i + 0.5f) * 0.1f, 0.0f, -2.0f + (k + 0.5f) * 0.1f);
          if ((Vec3(p.x(), 0, p.z()) - c).norm() < control::kBodyRadius - 0.1f) return false;
        }
    }
    a = b;
  }
  return true;
}

}  // namespace

TEST_CASE("path grid: walks around a wall, ends on the goal, keeps the body clear") {
  Room room;
  const Vec3 start(-1.0f, 0.0f, -1.0f), goal(-1.0f, 0.0f, 1.0f);
  std::vector<Vec3> path;
  REQUIRE(control::FindPath(room.grid, start, goal, &path).ok());
  REQUIRE(path.size() >= 2);  // at least one corner, then the goal
  CHECK((path.back() - goal).norm() < 1e-6f);
  bool passes_the_gap = false;
  for (const Vec3& p : path) passes_the_gap = passes_the_gap || p.x() > 0.8f;
  CHECK(passes_the_gap);
  CHECK(Clear(room, start, path));
}

TEST_CASE("path grid: a straight line when nothing is in the way; refusals") {
  Room room;
  std::vector<Vec3> path;
  REQUIRE(control::FindPath(room.grid, Vec3(-1.5f, 0, -1.5f), Vec3(1.5f, 0, -1.0f), &path).ok());
  CHECK(path.size() == 1);
  // A wall closing the gap leaves no path.
  for (int i = 28; i < 40; ++i) room.cells[20 * 40 + i] = 1;
  CHECK(control::FindPath(room.grid, Vec3(-1.0f, 0, -1.0f), Vec3(-1.0f, 0, 1.0f), &path).code == ROAM_ERROR_INVALID_ARGUMENT);
  control::OccupancyGrid bad = room.grid;
  bad.width = 41;  // cells no longer match
  CHECK(control::FindPath(bad, Vec3::Zero(), Vec3::Zero(), &path).code == ROAM_ERROR_INVALID_ARGUMENT);
}

}  // namespace roam
