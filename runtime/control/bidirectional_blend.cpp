#include "control/bidirectional_blend.h"

#include <algorithm>
#include <cmath>

namespace roam::control {

float MeanJointDistance(std::span<const math::Vec3> a, std::span<const math::Vec3> b) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0.0f;
  float sum = 0.0f;
  for (size_t j = 0; j < n; ++j) sum += (a[j] - b[j]).norm();
  return sum / static_cast<float>(n);
}

float BidirectionalWeight(float action_value, float mean_joint_distance) {
  const float sigmoid = 1.0f / (1.0f + std::exp(-kBlendSharpness * (mean_joint_distance - kBlendDistance)));
  return std::clamp(action_value, 0.0f, 1.0f) * (1.0f - sigmoid);
}

}  // namespace roam::control
