// Adam (Kingma & Ba 2015) over a fixed-size parameter vector with one learning rate per
// parameter, as the goal-pose optimiser needs (translations and rotations move at different
// rates). Bias-corrected moments; buffers sized once by Reset, no allocation per Step.
#pragma once
#include <span>
#include <vector>

namespace roam::gps {

class Adam {
 public:
  // Sizes the moments for `count` parameters and zeroes them and the step counter.
  void Reset(int count, float beta1 = 0.9f, float beta2 = 0.999f, float epsilon = 1e-8f);
  // Parameters that share one second moment (the mean of their squared gradients), so that a
  // step does not depend on how the axes of a vector are turned: group[i] names parameter i's
  // group, 0 ≤ group[i] < count. Call after Reset; allocates. Without it each is its own.
  void ShareSecondMoments(std::span<const int> group);
  // params -= lr_i · m̂ / (sqrt(v̂) + ε) for each i. The spans must hold `count` floats.
  void Step(std::span<float> params, std::span<const float> gradient, std::span<const float> learning_rates);
  int steps() const { return steps_; }

 private:
  std::vector<float> m_, v_;
  std::vector<int> group_;          // empty: no sharing
  std::vector<float> group_square_, group_count_;  // per group, scratch of Step
  float beta1_ = 0.9f, beta2_ = 0.999f, epsilon_ = 1e-8f;
  double beta1_power_ = 1.0, beta2_power_ = 1.0;
  int steps_ = 0;
};

}  // namespace roam::gps
