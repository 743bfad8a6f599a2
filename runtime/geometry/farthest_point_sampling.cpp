#include "geometry/farthest_point_sampling.h"

#include <algorithm>

namespace roam {

int FarthestPointSample(std::span<const math::Vec3> points, int count, std::span<int> indices, std::span<float> scratch) {
  const int n = static_cast<int>(points.size());
  const int m = std::min(count, n);
  if (m <= 0 || static_cast<int>(indices.size()) < m || static_cast<int>(scratch.size()) < n) return 0;
  math::Vec3 mean = math::Vec3::Zero();
  for (const math::Vec3& p : points) mean += p;
  mean /= static_cast<float>(n);
  int first = 0;
  float best = -1.0f;
  for (int i = 0; i < n; ++i) {
    const float d = (points[i] - mean).squaredNorm();
    if (d > best) best = d, first = i;
  }
  // scratch[i]: squared distance from point i to the nearest chosen point.
  for (int i = 0; i < n; ++i) scratch[i] = (points[i] - points[first]).squaredNorm();
  indices[0] = first;
  for (int s = 1; s < m; ++s) {
    int next = 0;
    best = -1.0f;
    for (int i = 0; i < n; ++i) {
      if (scratch[i] > best) best = scratch[i], next = i;
    }
    indices[s] = next;
    const math::Vec3 chosen = points[next];
    for (int i = 0; i < n; ++i) scratch[i] = std::min(scratch[i], (points[i] - chosen).squaredNorm());
  }
  return m;
}

}  // namespace roam
