// Shared by the FK and goal-pose tests: random canonical-skeleton poses, their FK, and the
// central-difference perturbation of one pose parameter (root translation axis, or joint
// j's tangent rotation q_j <- q_j Exp(±h e_a)) that PoseGradientJob's gradients are
// checked against.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "math/rotation.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"

namespace roam::test {

struct PoseSample {
  math::Vec3 root = math::Vec3(0.3f, 0.9f, -0.2f);
  std::vector<math::Quat> local;
};

// Local rotations with rotation vectors drawn from N(0, sigma²) per component.
inline PoseSample RandomPose(uint32_t seed, float sigma = 0.6f) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, sigma);
  PoseSample p;
  for (int j = 0; j < kCanonicalJointCount; ++j) p.local.push_back(math::QuatFromRotationVector(math::Vec3(n(rng), n(rng), n(rng))));
  return p;
}

inline std::vector<math::Vec3> Positions(const PoseSample& p, std::vector<math::Quat>* world_out = nullptr) {
  std::vector<math::Quat> world(kCanonicalJointCount);
  std::vector<math::Vec3> pos(kCanonicalJointCount);
  ForwardKinematicsJob fk;
  fk.skeleton = &CanonicalSkeleton();
  fk.root_translation = p.root;
  fk.local_rotations = p.local;
  fk.world_rotations = world;
  fk.world_positions = pos;
  REQUIRE(fk.Run());
  if (world_out) *world_out = world;
  return pos;
}

// The number of pose parameters in PoseGradientJob's order: root translation, then 3 per joint.
inline constexpr int kPoseParameterCount = 3 + 3 * kCanonicalJointCount;

// `pose` with parameter `c` moved by `step` (a translation in metres or a tangent angle).
inline PoseSample Perturbed(const PoseSample& pose, int c, float step) {
  PoseSample out = pose;
  if (c < 3) {
    out.root[c] += step;
  } else {
    const int j = (c - 3) / 3, a = (c - 3) % 3;
    out.local[j] = pose.local[j] * math::QuatFromRotationVector(math::Vec3::Unit(a) * step);
  }
  return out;
}

struct GradientComparison {
  double worst = 0.0;    // largest |central difference - analytic| over all parameters
  double largest = 0.0;  // largest |analytic| component, to scale the tolerance
};

// Compares PoseGradientJob-style gradients of `energy(PoseSample)` with central differences.
template <typename Energy>
GradientComparison CompareWithFiniteDifferences(const PoseSample& pose, Energy&& energy, const math::Vec3& root_gradient,
                                                std::span<const math::Vec3> rotation_gradients, float h = 1e-3f) {
  GradientComparison out;
  for (int c = 0; c < kPoseParameterCount; ++c) {
    const double analytic = c < 3 ? root_gradient[c] : rotation_gradients[(c - 3) / 3][(c - 3) % 3];
    const double fd = (static_cast<double>(energy(Perturbed(pose, c, h))) - static_cast<double>(energy(Perturbed(pose, c, -h)))) / (2.0 * h);
    out.worst = std::max(out.worst, std::abs(fd - analytic));
    out.largest = std::max(out.largest, std::abs(analytic));
  }
  return out;
}

}  // namespace roam::test
