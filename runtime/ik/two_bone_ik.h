// Two-bone IK (hip-knee-ankle, shoulder-elbow-wrist) in world space: the rotations that bring
// the end joint onto a target while keeping both bone lengths and the chain's bend plane.
// Used by the motion database builder to refit legs after moving the pelvis, and by the foot
// contact IK of the animation runtime. Allocation-free.
#pragma once
#include "math/types.h"

namespace roam {

struct TwoBoneIkResult {
  // World-frame rotations to apply in this order: root_world' = root_delta * root_world,
  // mid_world' = mid_delta * mid_world (mid_delta already includes root_delta).
  math::Quat root_delta = math::Quat::Identity();
  math::Quat mid_delta = math::Quat::Identity();
  bool reached = false;  // false when the target is out of reach (the chain is stretched toward it)
};

// root, mid, end: current world positions. `pole` is used as bend-plane normal hint only when
// the chain is straight (its current bend plane undefined).
TwoBoneIkResult SolveTwoBoneIk(const math::Vec3& root, const math::Vec3& mid, const math::Vec3& end,
                               const math::Vec3& target, const math::Vec3& pole);

}  // namespace roam
