#include "eval/success_curve.h"

#include <algorithm>
#include <cmath>

namespace roam::sdk {

SuccessCurve MakeSuccessCurve(std::span<const float> values, float max_threshold, int steps) {
  SuccessCurve c;
  steps = std::max(steps, 1);
  for (int i = 0; i <= steps; ++i) {
    const float t = max_threshold * static_cast<float>(i) / static_cast<float>(steps);
    int within = 0;
    for (float v : values) within += std::isfinite(v) && v <= t;
    c.thresholds.push_back(t);
    c.fractions.push_back(values.empty() ? 0.0f : static_cast<float>(within) / static_cast<float>(values.size()));
  }
  double area = 0.0;
  for (int i = 0; i < steps; ++i) area += 0.5 * (c.fractions[i] + c.fractions[i + 1]) / steps;
  c.area = static_cast<float>(area);
  return c;
}

}  // namespace roam::sdk
