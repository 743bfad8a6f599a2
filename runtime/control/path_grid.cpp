#include "control/path_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace roam::control {
namespace {

using math::Vec3;

struct Cell {
  int i, k;
};

class Grid {
 public:
  explicit Grid(const OccupancyGrid& g) : g_(g), blocked_(static_cast<size_t>(g.width) * g.depth, 0) {
    // Grow every obstacle by the body radius.
    const int r = static_cast<int>(std::ceil(kBodyRadius / g.cell_size));
    for (int k = 0; k < g.depth; ++k)
      for (int i = 0; i < g.width; ++i) {
        if (!g.cells[Index(i, k)]) continue;
        for (int dk = -r; dk <= r; ++dk)
          for (int di = -r; di <= r; ++di)
            if (di * di + dk * dk <= r * r && Inside(i + di, k + dk)) blocked_[Index(i + di, k + dk)] = 1;
      }
  }
  bool Inside(int i, int k) const { return i >= 0 && k >= 0 && i < g_.width && k < g_.depth; }
  size_t Index(int i, int k) const { return static_cast<size_t>(k) * g_.width + i; }
  Cell CellOf(const Vec3& p) const {
    return {std::clamp(static_cast<int>(std::floor((p.x() - g_.origin_x) / g_.cell_size)), 0, g_.width - 1),
            std::clamp(static_cast<int>(std::floor((p.z() - g_.origin_z) / g_.cell_size)), 0, g_.depth - 1)};
  }
  Vec3 Centre(Cell c) const {
    return Vec3(g_.origin_x + (c.i + 0.5f) * g_.cell_size, 0.0f, g_.origin_z + (c.k + 0.5f) * g_.cell_size);
  }
  bool Blocked(int i, int k) const { return !Inside(i, k) || blocked_[Index(i, k)]; }
  // Frees a disc (the start and the goal may touch furniture).
  void Clear(Cell c, float radius) {
    const int r = static_cast<int>(std::ceil(radius / g_.cell_size));
    for (int dk = -r; dk <= r; ++dk)
      for (int di = -r; di <= r; ++di)
        if (Inside(c.i + di, c.k + dk) && !g_.cells[Index(c.i + di, c.k + dk)]) blocked_[Index(c.i + di, c.k + dk)] = 0;
    blocked_[Index(c.i, c.k)] = 0;
  }
  // Whether the straight segment between two cell centres crosses no blocked cell.
  bool Visible(Cell a, Cell b) const {
    const int steps = 2 * std::max(std::abs(b.i - a.i), std::abs(b.k - a.k)) + 1;
    for (int s = 0; s <= steps; ++s) {
      const float t = static_cast<float>(s) / steps;
      const int i = static_cast<int>(std::lround(a.i + t * (b.i - a.i))), k = static_cast<int>(std::lround(a.k + t * (b.k - a.k)));
      if (Blocked(i, k)) return false;
    }
    return true;
  }
  int Width() const { return g_.width; }
  int Depth() const { return g_.depth; }

 private:
  const OccupancyGrid& g_;
  std::vector<uint8_t> blocked_;
};

}  // namespace

Status FindPath(const OccupancyGrid& occupancy, const Vec3& start, const Vec3& goal, std::vector<Vec3>* path) {
  if (occupancy.width < 1 || occupancy.depth < 1 || !(occupancy.cell_size > 0.0f) ||
      occupancy.cells.size() != static_cast<size_t>(occupancy.width) * occupancy.depth)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "FindPath: the grid's size and cells disagree");
  Grid grid(occupancy);
  const Cell from = grid.CellOf(start), to = grid.CellOf(goal);
  grid.Clear(from, kBodyRadius);
  grid.Clear(to, kBodyRadius);
  const int w = grid.Width(), n = w * grid.Depth();
  std::vector<float> cost(n, std::numeric_limits<float>::infinity());
  std::vector<int> came(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const auto h = [&](int i, int k) { return std::hypot(static_cast<float>(i - to.i), static_cast<float>(k - to.k)); };
  const int first = from.k * w + from.i, last = to.k * w + to.i;
  cost[first] = 0.0f;
  open.push({h(from.i, from.k), first});
  while (!open.empty()) {
    const auto [f, index] = open.top();
    open.pop();
    if (index == last) break;
    const int i = index % w, k = index / w;
    if (f - h(i, k) > cost[index] + 1e-4f) continue;  // a stale entry
    for (int dk = -1; dk <= 1; ++dk)
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dk == 0) || grid.Blocked(i + di, k + dk)) continue;
        if (di != 0 && dk != 0 && (grid.Blocked(i + di, k) || grid.Blocked(i, k + dk))) continue;  // no corner cutting
        const int next = (k + dk) * w + (i + di);
        const float c = cost[index] + ((di != 0 && dk != 0) ? 1.41421356f : 1.0f);
        if (c < cost[next]) {
          cost[next] = c;
          came[next] = index;
          open.push({c + h(i + di, k + dk), next});
        }
      }
  }
  if (came[last] < 0 && last != first)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "FindPath: no free path to the approach point on the occupancy map");
  std::vector<Cell> cells;
  for (int at = last; at != -1; at = came[at]) cells.push_back({at % w, at / w});
  std::reverse(cells.begin(), cells.end());  // from .. to
  // Keep only the corners line of sight needs.
  path->clear();
  size_t anchor = 0;
  for (size_t c = 2; c < cells.size(); ++c) {
    if (!grid.Visible(cells[anchor], cells[c])) {
      anchor = c - 1;
      path->push_back(grid.Centre(cells[anchor]));
    }
  }
  path->push_back(Vec3(goal.x(), 0.0f, goal.z()));
  return Status::Ok();
}

}  // namespace roam::control
