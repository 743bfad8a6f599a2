#include "gps/seat_region.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace roam::gps {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr size_t kReachNeighbour = 4;
constexpr float kGridCell = 0.05f;  // metres: LinkReach's search grid
constexpr std::pair<float, float> kReachRange{0.03f, 0.25f};  // metres
constexpr std::pair<float, float> kCoverAbove{0.02f, 0.50f};  // what hides a point from above (a side face too)
constexpr float kLowestSeat = 0.15f;  // metres above the floor: lower surfaces are a base
constexpr int kFewestPoints = 8;      // a smaller patch is no surface
constexpr float kSittableDepth = 0.08f;  // a surface 16 cm across or more can be sat on
constexpr float kSnapColumn = 0.10f;  // the snap height: surface points this close horizontally
constexpr std::pair<float, float> kBackAbove{0.15f, 0.80f};  // a backrest: this high above the seat ...
constexpr float kBackOutside = 0.25f;  // ... over the seat or this far beyond its edge (which stops short of a backrest)
constexpr float kBackRadius = 1.00f;   // ... and this close to the snap point (a long or curved sofa's own stretch)
constexpr int kFewestBackPoints = 20;
constexpr float kBackOffset = 0.08f;   // metres behind the snap point, on average
constexpr int kMaxCells = 250000;     // grid cap (a 10 m sofa still fits at 2 cm)

using Uv = SeatRegion::Uv2;

float Distance(Uv a, Uv b) { return std::hypot(a.u - b.u, a.v - b.v); }


// Per point, how far its surface neighbours reach: twice the distance to its 4th nearest
// point. For random samples that links about 16 neighbours, well above 2D percolation's 4.5,
// so a sparsely sampled sofa seat stays one surface and a dense chair seat does not bridge
// to a rail 10 cm away.
// The 4th-neighbour search runs on a uniform grid of kGridCell cubes: when the 4th nearest
// point among the 27 cubes around a point is within one cube, it is exact; otherwise (sparse
// places) that point falls back to all points.
std::vector<float> LinkReach(std::span<const math::Vec3> cloud) {
  math::Vec3 lo = cloud[0];
  for (const math::Vec3& p : cloud) lo = lo.cwiseMin(p);
  auto key = [&](const math::Vec3& p) {
    const math::Vec3 c = (p - lo) / kGridCell;
    return std::array<int, 3>{static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z())};
  };
  std::vector<std::pair<std::array<int, 3>, size_t>> cells(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) cells[i] = {key(cloud[i]), i};
  std::sort(cells.begin(), cells.end());
  auto range = [&](const std::array<int, 3>& k) {
    const auto first = std::lower_bound(cells.begin(), cells.end(), std::pair{k, size_t{0}});
    auto last = first;
    while (last != cells.end() && last->first == k) ++last;
    return std::pair{first, last};
  };
  std::vector<float> reach(cloud.size()), d2;
  for (size_t i = 0; i < cloud.size(); ++i) {
    d2.clear();
    const std::array<int, 3> k = key(cloud[i]);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [first, last] = range({k[0] + dx, k[1] + dy, k[2] + dz});
          for (auto it = first; it != last; ++it) d2.push_back((cloud[i] - cloud[it->second]).squaredNorm());
        }
      }
    }
    if (d2.size() <= kReachNeighbour || [&] {
          std::nth_element(d2.begin(), d2.begin() + kReachNeighbour, d2.end());
          return d2[kReachNeighbour] > kGridCell * kGridCell;
        }()) {
      d2.resize(cloud.size());
      for (size_t j = 0; j < cloud.size(); ++j) d2[j] = (cloud[i] - cloud[j]).squaredNorm();
      std::nth_element(d2.begin(), d2.begin() + kReachNeighbour, d2.end());  // d2[0] is the point itself
    }
    reach[i] = std::clamp(2.0f * std::sqrt(d2[kReachNeighbour]), kReachRange.first, kReachRange.second);
  }
  return reach;
}

// Points one could sit on: 15 cm or more above the floor and open to the sky (nothing 5–50 cm
// above within half their reach), so a cushion's top and not the platform under it.
std::vector<size_t> ExposedPoints(std::span<const math::Vec3> cloud, std::span<const float> reach, float floor) {
  std::vector<size_t> exposed;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const math::Vec3& p = cloud[i];
    if (p.y() < floor + kLowestSeat) continue;
    bool covered = false;
    for (size_t j = 0; j < cloud.size() && !covered; ++j) {
      const math::Vec3& q = cloud[j];
      const float above = q.y() - p.y();
      covered = above > kCoverAbove.first && above < kCoverAbove.second && std::hypot(q.x() - p.x(), q.z() - p.z()) < 0.5f * reach[i];
    }
    if (!covered) exposed.push_back(i);
  }
  return exposed;
}

// The exposed points split into surfaces: linked when within either's reach horizontally and
// the height changes by at most half that distance plus 1 cm (a cushion's curve, not a
// backrest or a front panel).
std::vector<std::vector<size_t>> Surfaces(std::span<const math::Vec3> cloud, std::span<const float> reach, std::span<const size_t> exposed) {
  std::vector<std::vector<size_t>> surfaces;
  std::vector<char> taken(exposed.size(), 0);
  for (size_t seed = 0; seed < exposed.size(); ++seed) {
    if (taken[seed]) continue;
    std::vector<size_t> members, frontier{seed};
    taken[seed] = 1;
    while (!frontier.empty()) {
      const size_t a = frontier.back();
      frontier.pop_back();
      members.push_back(exposed[a]);
      const math::Vec3& p = cloud[exposed[a]];
      for (size_t b = 0; b < exposed.size(); ++b) {
        if (taken[b]) continue;
        const math::Vec3& q = cloud[exposed[b]];
        const float across = std::hypot(p.x() - q.x(), p.z() - q.z());
        if (across <= std::max(reach[exposed[a]], reach[exposed[b]]) && std::abs(p.y() - q.y()) <= 0.5f * across + 0.01f) {
          taken[b] = 1, frontier.push_back(b);
        }
      }
    }
    if (static_cast<int>(members.size()) >= kFewestPoints) surfaces.push_back(std::move(members));
  }
  return surfaces;
}

// One surface seen from above, on the region's grid: closed over the gaps between samples
// (dilated by ¾ of each point's reach, eroded by ¾ of the median reach: gaps up to 1.5 reach
// close, holes inside are filled) with its signed distance to the edge. `region` holds the frame (origin, yaw); the rest is filled here.
void Rasterise(std::span<const math::Vec3> cloud, std::span<const float> reach, std::span<const size_t> members, SeatRegion* region) {
  std::vector<Uv> points;
  std::vector<float> radii;
  for (size_t i : members) points.push_back(region->Local(cloud[i])), radii.push_back(0.75f * reach[i]);
  float umin = points[0].u, umax = umin, vmin = points[0].v, vmax = vmin;
  for (const Uv& p : points) umin = std::min(umin, p.u), umax = std::max(umax, p.u), vmin = std::min(vmin, p.v), vmax = std::max(vmax, p.v);
  const float pad = *std::max_element(radii.begin(), radii.end()) + 0.04f;
  // Cells on the lattice origin + k·cell (symmetric under a half turn, like the principal axis).
  const float cell = std::max(0.02f, std::sqrt((umax - umin + 2 * pad) * (vmax - vmin + 2 * pad) / kMaxCells));
  const int ku = static_cast<int>(std::floor((umin - pad) / cell)), kv = static_cast<int>(std::floor((vmin - pad) / cell));
  const int columns = static_cast<int>(std::ceil((umax + pad) / cell)) - ku + 1;
  const int rows = static_cast<int>(std::ceil((vmax + pad) / cell)) - kv + 1;
  const float u0 = ku * cell, v0 = kv * cell;
  const int cells = columns * rows;
  region->cell = cell, region->columns = columns, region->rows = rows, region->u0 = u0, region->v0 = v0;
  auto centre = [&](int i) { return region->CellCentre(i); };
  std::vector<char> dilated(cells, 0), inside(cells, 0);
  for (size_t k = 0; k < points.size(); ++k) {
    const int window = static_cast<int>(std::ceil(radii[k] / cell));
    const int x = static_cast<int>(std::lround((points[k].u - u0) / cell)), y = static_cast<int>(std::lround((points[k].v - v0) / cell));
    for (int dy = -window; dy <= window; ++dy) {
      for (int dx = -window; dx <= window; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < columns && ny < rows && Distance(points[k], centre(ny * columns + nx)) <= radii[k]) {
          dilated[ny * columns + nx] = 1;
        }
      }
    }
  }
  // Cells of `state` that touch a cell of the other state: the boundary distances run to.
  auto boundary = [&](const std::vector<char>& grid, char state) {
    std::vector<Uv> edge;
    for (int i = 0; i < cells; ++i) {
      if (grid[i] != state) continue;
      const int x = i % columns, y = i / columns;
      bool touches = false;
      for (int dy = -1; dy <= 1 && !touches; ++dy) {
        for (int dx = -1; dx <= 1 && !touches; ++dx) {
          const int nx = x + dx, ny = y + dy;
          touches = nx >= 0 && ny >= 0 && nx < columns && ny < rows && grid[ny * columns + nx] != state;
        }
      }
      if (touches) edge.push_back(centre(i));
    }
    return edge;
  };
  auto nearest = [](const std::vector<Uv>& set, Uv q) {
    float best = std::numeric_limits<float>::infinity();
    for (const Uv& p : set) best = std::min(best, Distance(p, q));
    return best;
  };
  std::vector<float> sorted = radii;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float erosion = sorted[sorted.size() / 2];
  const std::vector<Uv> dilated_outside = boundary(dilated, 0);
  bool any = false;
  for (int i = 0; i < cells; ++i) any |= (inside[i] = dilated[i] && nearest(dilated_outside, centre(i)) > erosion);
  if (!any) return;  // too thin to sit on
  // Holes: outside cells that the grid's border cannot reach through outside cells.
  std::vector<char> open(cells, 0);
  std::vector<int> frontier;
  for (int i = 0; i < cells; ++i) {
    const int x = i % columns, y = i / columns;
    if (!inside[i] && (x == 0 || y == 0 || x == columns - 1 || y == rows - 1)) open[i] = 1, frontier.push_back(i);
  }
  while (!frontier.empty()) {
    const int i = frontier.back();
    frontier.pop_back();
    const int x = i % columns, y = i / columns;
    for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int nx = x + dx, ny = y + dy, n = ny * columns + nx;
      if (nx >= 0 && ny >= 0 && nx < columns && ny < rows && !inside[n] && !open[n]) open[n] = 1, frontier.push_back(n);
    }
  }
  for (int i = 0; i < cells; ++i) inside[i] = !open[i];
  const std::vector<Uv> outer = boundary(inside, 0), inner = boundary(inside, 1);
  region->depth.assign(cells, 0.0f);
  region->deepest = 0.0f;
  for (int i = 0; i < cells; ++i) {
    region->depth[i] = inside[i] ? nearest(outer, centre(i)) - 0.5f * cell : 0.5f * cell - nearest(inner, centre(i));
    region->deepest = std::max(region->deepest, region->depth[i]);
  }
  region->points = static_cast<int>(members.size());
}

// The snap point on a rasterised surface: the depth-weighted centroid of its deep half (the
// cells at least half the deepest depth inside), which moves smoothly with the points; if
// that falls off the surface (a U-shaped sofa), the deep cell nearest it. Its height is the
// mean of the surface points within 10 cm of it.
math::Vec3 SnapPoint(std::span<const math::Vec3> cloud, std::span<const size_t> members, const SeatRegion& region) {
  const int cells = region.columns * region.rows;
  auto centre = [&](int i) { return region.CellCentre(i); };
  Uv snap{0, 0};
  float weight = 0.0f;
  for (int i = 0; i < cells; ++i) {
    const float w = region.depth[i] - 0.5f * region.deepest;
    if (w <= 0.0f) continue;
    snap.u += w * centre(i).u, snap.v += w * centre(i).v, weight += w;
  }
  if (weight > 0.0f) snap.u /= weight, snap.v /= weight;
  if (region.Depth(region.ToWorld(snap.u, snap.v)) < 0.5f * region.deepest) {
    float best = std::numeric_limits<float>::infinity();
    Uv nearest = snap;
    for (int i = 0; i < cells; ++i) {
      if (region.depth[i] >= 0.5f * region.deepest && Distance(centre(i), snap) < best) best = Distance(centre(i), snap), nearest = centre(i);
    }
    snap = nearest;
  }
  const math::Vec3 world = region.ToWorld(snap.u, snap.v);
  float height = 0.0f, all = 0.0f;
  int near = 0;
  for (size_t i : members) {
    all += cloud[i].y();
    if (Distance(region.Local(cloud[i]), snap) <= kSnapColumn) height += cloud[i].y(), ++near;
  }
  return math::Vec3(world.x(), near > 0 ? height / near : all / static_cast<float>(members.size()), world.z());
}

// Sets region->front away from the backrest, if there is one (see SeatRegion::has_front).
void FindFront(std::span<const math::Vec3> cloud, SeatRegion* region) {
  math::Vec3 behind = math::Vec3::Zero();
  int count = 0;
  for (const math::Vec3& p : cloud) {
    const float above = p.y() - region->snap.y();
    if (above < kBackAbove.first || above > kBackAbove.second || region->Depth(p) < -kBackOutside) continue;
    if (std::hypot(p.x() - region->snap.x(), p.z() - region->snap.z()) > kBackRadius) continue;
    behind += math::Vec3(p.x() - region->snap.x(), 0.0f, p.z() - region->snap.z());
    ++count;
  }
  if (count < kFewestBackPoints) return;
  behind /= static_cast<float>(count);
  if (behind.norm() < kBackOffset) return;
  region->has_front = true;
  region->front = -behind.normalized();
}

}  // namespace

float PrincipalYaw(std::span<const math::Vec3> cloud) {
  double mx = 0, mz = 0;
  for (const math::Vec3& p : cloud) mx += p.x(), mz += p.z();
  const double n = static_cast<double>(std::max<size_t>(cloud.size(), 1));
  mx /= n, mz /= n;
  double cxx = 0, czz = 0, cxz = 0;
  for (const math::Vec3& p : cloud) {
    const double dx = p.x() - mx, dz = p.z() - mz;
    cxx += dx * dx, czz += dz * dz, cxz += dx * dz;
  }
  // Major axis direction (cos a, sin a) in (x, z); a yaw φ about +Y takes +x to (cos φ, −sin φ).
  const double a = 0.5 * std::atan2(2.0 * cxz, cxx - czz);
  double yaw = std::fmod(-a, static_cast<double>(kPi));
  if (yaw < 0) yaw += kPi;
  return static_cast<float>(yaw);
}

math::Vec3 SeatSnapPoint(std::span<const math::Vec3> cloud) {
  SeatRegion region;
  if (!BuildSeatRegion(cloud, &region).ok()) return math::Vec3::Zero();
  return region.snap;
}

Status BuildSeatRegion(std::span<const math::Vec3> cloud, SeatRegion* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSeatRegion: out is null");
  if (cloud.size() < 8) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSeatRegion: fewer than 8 points");
  math::Vec3 centre = math::Vec3::Zero();
  float floor = std::numeric_limits<float>::infinity();
  for (const math::Vec3& p : cloud) {
    if (!p.allFinite()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSeatRegion: a point is not finite");
    centre += p, floor = std::min(floor, p.y());
  }
  centre /= static_cast<float>(cloud.size());
  SeatRegion frame;  // what every candidate shares: the grid frame, the floor; no surface yet
  frame.origin = math::Vec3(centre.x(), 0.0f, centre.z());
  frame.yaw = PrincipalYaw(cloud);
  frame.snap = centre;
  frame.floor = floor;
  SeatRegion best = frame;
  const std::vector<float> reach = LinkReach(cloud);
  const std::vector<size_t> exposed = ExposedPoints(cloud, reach, floor);
  // The lowest surface wide enough to sit on (its deepest point 8 cm or more from the edge):
  // a seat, not a backrest's top or an armrest above it, nor a footrest ring. If none is that
  // wide, the widest. Ties: the first found.
  std::vector<size_t> chosen;
  float chosen_height = std::numeric_limits<float>::infinity();
  for (const std::vector<size_t>& members : Surfaces(cloud, reach, exposed)) {
    SeatRegion region = frame;
    Rasterise(cloud, reach, members, &region);
    if (region.empty()) continue;
    float height = 0.0f;
    for (size_t i : members) height += cloud[i].y();
    height /= static_cast<float>(members.size());
    const bool sittable = region.deepest >= kSittableDepth, best_sittable = !best.empty() && best.deepest >= kSittableDepth;
    const bool better = best.empty() || (sittable && !best_sittable) || (sittable && best_sittable && height < chosen_height) ||
                        (!sittable && !best_sittable && region.deepest > best.deepest);
    if (better) best = std::move(region), chosen = members, chosen_height = height;
  }
  if (!best.empty()) {
    best.snap = SnapPoint(cloud, chosen, best);
    FindFront(cloud, &best);
  }
  *out = std::move(best);
  return Status::Ok();
}

SeatRegion::Uv2 SeatRegion::Local(const math::Vec3& p) const {
  const float c = std::cos(yaw), s = std::sin(yaw);
  const float dx = p.x() - origin.x(), dz = p.z() - origin.z();
  return {c * dx - s * dz, s * dx + c * dz};
}

SeatRegion::Uv2 SeatRegion::CellCentre(int i) const { return {u0 + (i % columns) * cell, v0 + (i / columns) * cell}; }

math::Vec3 SeatRegion::ToWorld(float u, float v) const {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return math::Vec3(origin.x() + c * u + s * v, 0.0f, origin.z() - s * u + c * v);
}

float SeatRegion::Depth(const math::Vec3& p, math::Vec3* gradient) const {
  if (gradient != nullptr) gradient->setZero();
  if (depth.empty()) return -std::numeric_limits<float>::infinity();
  const float c = std::cos(yaw), s = std::sin(yaw);
  const Uv2 q = Local(p);
  const float fu = (q.u - u0) / cell, fv = (q.v - v0) / cell;
  const float cu = std::clamp(fu, 0.0f, static_cast<float>(columns - 1)), cv = std::clamp(fv, 0.0f, static_cast<float>(rows - 1));
  const int iu = std::clamp(static_cast<int>(cu), 0, std::max(columns - 2, 0)), iv = std::clamp(static_cast<int>(cv), 0, std::max(rows - 2, 0));
  const int iu1 = std::min(iu + 1, columns - 1), iv1 = std::min(iv + 1, rows - 1);
  const float a = cu - iu, b = cv - iv;
  const float d00 = depth[iv * columns + iu], d10 = depth[iv * columns + iu1];
  const float d01 = depth[iv1 * columns + iu], d11 = depth[iv1 * columns + iu1];
  float value = (1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11;
  float gu = ((1 - b) * (d10 - d00) + b * (d11 - d01)) / cell, gv = ((1 - a) * (d01 - d00) + a * (d11 - d10)) / cell;
  // Beyond the grid (whose border is outside the surface) the depth keeps falling.
  const float ou = (fu - cu) * cell, ov = (fv - cv) * cell, off = std::hypot(ou, ov);
  if (off > 0.0f) {
    value -= off;
    if (ou != 0.0f) gu = -ou / off;
    if (ov != 0.0f) gv = -ov / off;
  }
  if (gradient != nullptr) *gradient = math::Vec3(c * gu + s * gv, 0.0f, -s * gu + c * gv);
  return value;
}

}  // namespace roam::gps
