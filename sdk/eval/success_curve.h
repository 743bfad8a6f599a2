// Success curves and their areas (paper supplementary, Fig. "AUC"): the fraction of cases
// whose error is within an allowed threshold, for thresholds 0..max, and the area under it
// normalised by the range (1: every case succeeds at every threshold, 0: none ever does).
#pragma once
#include <span>
#include <vector>

namespace roam::sdk {

struct SuccessCurve {
  std::vector<float> thresholds;  // evenly spaced, 0 .. max
  std::vector<float> fractions;   // of values <= threshold (non-finite values never succeed)
  float area = 0.0f;              // trapezoidal, divided by max
};

// `steps` + 1 thresholds from 0 to `max_threshold` (> 0). An empty `values` gives zeros.
SuccessCurve MakeSuccessCurve(std::span<const float> values, float max_threshold, int steps);

}  // namespace roam::sdk
