#include "gps/pose_priors.h"

#include <cmath>

#include "math/rotation.h"
#include "skeleton/forward_kinematics.h"

namespace roam::gps {

JointLimits::JointLimits() {
  lower.fill(math::Vec3::Constant(-4.0f));
  upper.fill(math::Vec3::Constant(4.0f));
}

Status ComputeJointLimits(std::span<const Clip* const> clips, float relax, JointLimits* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeJointLimits: out is null");
  if (!std::isfinite(relax) || relax < 0.0f) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeJointLimits: relax must be finite and >= 0");
  JointLimits limits;
  limits.lower.fill(math::Vec3::Constant(INFINITY));
  limits.upper.fill(math::Vec3::Constant(-INFINITY));
  int frames = 0;
  for (const Clip* clip : clips) {
    if (clip == nullptr || clip->skeleton.JointCount() != kCanonicalJointCount) {
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeJointLimits: every clip must be on the canonical skeleton");
    }
    for (int f = 0; f < clip->FrameCount(); ++f, ++frames) {
      for (int j = 0; j < kCanonicalJointCount; ++j) {
        const math::Vec3 theta = math::RotationVectorFromQuat(clip->Rotation(f, j));
        limits.lower[j] = limits.lower[j].cwiseMin(theta);
        limits.upper[j] = limits.upper[j].cwiseMax(theta);
      }
    }
  }
  if (frames == 0) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeJointLimits: the clips hold no frames");
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    limits.lower[j].array() -= relax;
    limits.upper[j].array() += relax;
  }
  limits.lower[0].setConstant(-4.0f);  // the root orientation is free
  limits.upper[0].setConstant(4.0f);
  *out = limits;
  return Status::Ok();
}

float JointLimitPenalty(const JointLimits& limits, std::span<const math::Vec3> rotations, std::span<math::Vec3> rotation_gradients) {
  float penalty = 0.0f;
  for (int j = 1; j < kCanonicalJointCount; ++j) {
    for (int a = 0; a < 3; ++a) {
      const float v = rotations[j][a];
      const float excess = v > limits.upper[j][a] ? v - limits.upper[j][a] : v < limits.lower[j][a] ? v - limits.lower[j][a] : 0.0f;
      penalty += excess * excess;
      rotation_gradients[j][a] += 2.0f * excess;
    }
  }
  return penalty;
}

void CanonicalJointPositions(std::span<const math::Vec3> rotations, std::span<math::Vec3> out) {
  std::array<math::Quat, kCanonicalJointCount> local, world;
  local[0] = math::Quat::Identity();
  for (int j = 1; j < kCanonicalJointCount; ++j) local[j] = math::QuatFromRotationVector(rotations[j]);
  ForwardKinematicsJob fk{&CanonicalSkeleton(), math::Vec3::Zero(), local, {}, world, out};
  fk.Run();  // fixed sizes: cannot fail
}

}  // namespace roam::gps
