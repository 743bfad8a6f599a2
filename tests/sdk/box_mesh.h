// An axis-aligned box as a closed triangle mesh, for the sdk tests that need a simple seat.
#pragma once
#include <cstdint>

#include "geometry/mesh.h"

namespace roam::test {

// Box [lo, hi], 12 triangles, counter-clockwise seen from outside (outward normals).
inline TriangleMesh Box(const math::Vec3& lo, const math::Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Corner index bits: x = 1, y = 2, z = 4. Each face as two triangles.
  const uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  return m;
}

}  // namespace roam::test
