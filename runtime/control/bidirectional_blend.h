// Bidirectional pose blending (paper §3.2, DESIGN.md §2): the network predicts every joint
// twice, ego-centrically and as an offset in the goal-joint frame (the "inverse" pose). Near
// the goal the inverse prediction takes over, so the character lands on the goal pose instead
// of drifting around it:  w = action · (1 − sigmoid(20 · (d̄ − 0.25))), d̄ = mean joint distance
// between the current pose and the goal pose.
#pragma once
#include <span>

#include "math/types.h"

namespace roam::control {

inline constexpr float kBlendSharpness = 20.0f;  // per metre
inline constexpr float kBlendDistance = 0.25f;   // d̄ (m) at which w = action / 2

float MeanJointDistance(std::span<const math::Vec3> a, std::span<const math::Vec3> b);
float BidirectionalWeight(float action_value, float mean_joint_distance);

}  // namespace roam::control
