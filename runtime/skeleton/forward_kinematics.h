// Forward kinematics and its analytic derivatives, as small jobs in the ozz style:
// non-owning spans in and out, Validate() before Run(), no allocation in Run().
#pragma once
#include <span>

#include "motion/clip.h"

namespace roam {

// Local rotations (+ optional per-joint translations) -> world rotations and positions.
struct ForwardKinematicsJob {
  const Skeleton* skeleton = nullptr;
  math::Vec3 root_translation = math::Vec3::Zero();
  std::span<const math::Quat> local_rotations;     // one per joint
  std::span<const math::Vec3> local_translations;  // optional: one per joint, else rest offsets
  std::span<math::Quat> world_rotations;           // out, one per joint
  std::span<math::Vec3> world_positions;           // out, one per joint

  bool Validate() const;
  bool Run() const;
};

// FK of one frame of a clip: its root translation, rotations and (when the clip has them)
// per-joint translations. The spans hold one entry per joint; false on a bad frame or size.
bool ClipFrameForwardKinematics(const Clip& clip, int frame, std::span<math::Quat> world_rotations,
                                std::span<math::Vec3> world_positions);

// Gradient of a scalar energy E(positions) with respect to the pose parameters, given
// g_k = dE/dp_k for every joint: dE/d(root translation) and, per joint j, dE/d(delta_j)
// where delta_j perturbs the local rotation as q_j <- q_j * Exp(delta_j). O(joints).
// The transpose of PositionJacobianJob's matrix applied to g, without forming it.
struct PoseGradientJob {
  const Skeleton* skeleton = nullptr;
  std::span<const math::Quat> world_rotations;    // from ForwardKinematicsJob
  std::span<const math::Vec3> world_positions;
  std::span<const math::Vec3> position_gradients; // in: dE/dp per joint
  std::span<math::Vec3> rotation_gradients;       // out: dE/d(delta_j) per joint, local frame
  math::Vec3* root_translation_gradient = nullptr; // out
  std::span<math::Vec3> scratch;                  // two per joint (subtree sums)
  // Optional, one per joint: for points rigidly attached to joint k (p = p_k + R_k o, such as
  // the goal-pose query points around a joint), add each point's dE/dp into
  // position_gradients[k] and its moment (p - p_k) x dE/dp into attached_moments[k]. Empty:
  // no attached points.
  std::span<const math::Vec3> attached_moments;

  bool Validate() const;
  bool Run() const;
};

// The dense Jacobian d(world positions, 3J) / d(root translation 3, delta_0..delta_{J-1} 3J)
// in the same tangent parametrisation; rows 3k..3k+2 are joint k. Column-major J x (3+3J).
struct PositionJacobianJob {
  const Skeleton* skeleton = nullptr;
  std::span<const math::Quat> world_rotations;
  std::span<const math::Vec3> world_positions;
  std::span<float> jacobian;  // out: (3J) * (3 + 3J) floats, column-major

  bool Validate() const;
  bool Run() const;
};

// Chain rule from the tangent perturbation delta to a rotation-vector parameter theta with
// q = Exp(theta): dE/dtheta = Jr(theta)^T dE/ddelta.
math::Vec3 RotationVectorGradient(const math::Vec3& theta, const math::Vec3& tangent_gradient);

}  // namespace roam
