#include "gps/adam.h"

#include <algorithm>
#include <cmath>

namespace roam::gps {

void Adam::Reset(int count, float beta1, float beta2, float epsilon) {
  m_.assign(static_cast<size_t>(count), 0.0f);
  v_.assign(static_cast<size_t>(count), 0.0f);
  beta1_ = beta1;
  beta2_ = beta2;
  epsilon_ = epsilon;
  beta1_power_ = beta2_power_ = 1.0;
  steps_ = 0;
  group_.clear();
}

void Adam::ShareSecondMoments(std::span<const int> group) {
  group_.assign(group.begin(), group.end());
  group_square_.assign(m_.size(), 0.0f);
  group_count_.assign(m_.size(), 0.0f);
  for (int g : group_) group_count_[static_cast<size_t>(g)] += 1.0f;
}

void Adam::Step(std::span<float> params, std::span<const float> gradient, std::span<const float> learning_rates) {
  ++steps_;
  beta1_power_ *= beta1_;
  beta2_power_ *= beta2_;
  const float correction1 = static_cast<float>(1.0 - beta1_power_);
  const float correction2 = static_cast<float>(1.0 - beta2_power_);
  if (!group_.empty()) {
    std::fill(group_square_.begin(), group_square_.end(), 0.0f);
    for (size_t i = 0; i < m_.size(); ++i) group_square_[group_[i]] += gradient[i] * gradient[i];
  }
  for (size_t i = 0; i < m_.size(); ++i) {
    const float g = gradient[i];
    const float square = group_.empty() ? g * g : group_square_[group_[i]] / group_count_[group_[i]];
    m_[i] = beta1_ * m_[i] + (1.0f - beta1_) * g;
    v_[i] = beta2_ * v_[i] + (1.0f - beta2_) * square;
    const float m_hat = m_[i] / correction1;
    const float v_hat = v_[i] / correction2;
    params[i] -= learning_rates[i] * m_hat / (std::sqrt(v_hat) + epsilon_);
  }
}

}  // namespace roam::gps
