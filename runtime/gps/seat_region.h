// Where on an object one sits or lies, found from its points alone: the sitting surface seen
// from above as a 2D signed distance field, its snap point (the paper's hip-snap
// initialisation) and the cloud's principal horizontal axis. E_s keeps the hips over that
// surface, so a stool's legs or a sofa's front panel never count as "something under the hips".
//
// Everything is tied to the cloud (centroid, principal axis, its points), so a yaw-rotated and translated
// cloud gives the same region, rotated and translated with it (the solver's equivariance).
#pragma once
#include <span>
#include <vector>

#include "common/status.h"
#include "math/types.h"

namespace roam::gps {

// Angle about +Y of the cloud's principal horizontal axis, in [0, π).
float PrincipalYaw(std::span<const math::Vec3> cloud);

// The sitting surface seen from above. Found as the lowest of the cloud's near-horizontal
// surfaces that are open to the sky, 15 cm or more above the floor and 16 cm or more across:
// a seat, not a backrest's top, an armrest, a footrest ring or the platform under a cushion. Rasterised on
// a grid in the frame of the cloud's centroid and principal axis, with its signed distance.
struct SeatRegion {
  struct Uv2 {
    float u, v;
  };
  math::Vec3 snap = math::Vec3::Zero();    // the paper's hip-snap point: near the surface's middle, on it
  float floor = 0.0f;                      // the cloud's lowest point: the object stands on it
  math::Vec3 origin = math::Vec3::Zero();  // the grid frame: the cloud's centroid (y = 0) ...
  float yaw = 0.0f;                        // ... and its principal axis
  float cell = 0.02f;                      // metres
  int columns = 0, rows = 0;
  float u0 = 0.0f, v0 = 0.0f;              // the grid's corner in that frame
  std::vector<float> depth;                // signed horizontal distance to the edge, + inside (metres)
  float deepest = 0.0f;                    // the largest depth: half the narrowest width, roughly
  int points = 0;                          // cloud points on the surface
  // The way a sitter faces: away from a backrest (the points 15–80 cm above the seat, over it
  // or within 25 cm of its edge and within 1 m of the snap point, when their mean lies 8 cm
  // or more behind the snap point). Armrests, symmetric,
  // cancel out. No backrest (a stool, a bench): has_front is false.
  bool has_front = false;
  math::Vec3 front = math::Vec3::UnitZ();  // horizontal unit vector

  bool empty() const { return depth.empty(); }
  // Signed horizontal distance of p to the surface's edge (+ inside) and its gradient (world,
  // horizontal). Continuous (bilinear); outside the grid it falls off with the distance to it.
  float Depth(const math::Vec3& p, math::Vec3* gradient = nullptr) const;
  Uv2 Local(const math::Vec3& p) const;   // world -> grid frame (horizontal)
  math::Vec3 ToWorld(float u, float v) const;  // grid frame -> world, y = 0
  Uv2 CellCentre(int i) const;                 // of cell i (row-major), in the grid frame
};

// The snap point of BuildSeatRegion (the cloud's centroid if it finds no surface).
math::Vec3 SeatSnapPoint(std::span<const math::Vec3> cloud);

// ROAM_ERROR_INVALID_ARGUMENT for fewer than 8 points or non-finite ones. Allocates.
Status BuildSeatRegion(std::span<const math::Vec3> cloud, SeatRegion* out);

}  // namespace roam::gps
