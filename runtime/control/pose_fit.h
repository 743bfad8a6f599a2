// From the network's per-joint prediction (positions plus forward/up axes, not a rigid
// skeleton) to a pose of the canonical skeleton: world rotations whose bones point at the
// predicted child positions, twist from the predicted axes, positions by forward kinematics
// from the predicted hips. What comes out is always a valid skeleton (bones keep their
// length), so local rotations, retargeting and IK are well defined.
#pragma once
#include <span>

#include "math/types.h"

namespace roam::control {

// A rotation from a predicted forward (+Z) and up (+Y) axis; `fallback` when degenerate.
math::Quat RotationFromAxes(const math::Vec3& forward, const math::Vec3& up, const math::Quat& fallback);

struct PoseFitJob {
  std::span<const math::Vec3> target_positions;  // kJoints, world
  std::span<const math::Quat> target_rotations;  // kJoints, world (twist source)
  std::span<math::Quat> world_rotations;         // out
  std::span<math::Vec3> world_positions;         // out
  bool Run() const;
};

// World rotations -> local rotations of the canonical skeleton (joint 0's is its world one).
void LocalFromWorld(std::span<const math::Quat> world, std::span<math::Quat> local);

}  // namespace roam::control
