// The two pose priors of the goal-pose energy (paper §3.1, supplementary "SPD Optimisation"):
// joint-angle limits E_a and the canonical-pose regulariser E_r. Both keep the optimised
// pose on the manifold of plausible poses when the target seat differs from the reference.
//
// Angle parametrisation (a deliberate deviation from the paper's Euler angles, docs/gps.md):
// the bounds are per component of each joint's local rotation vector θ_j. Rotation vectors
// have no gimbal branch and E_a's gradient is exact and cheap; within ±90° the components
// behave like Euler angles.
#pragma once
#include <array>
#include <span>

#include "common/status.h"
#include "math/types.h"
#include "motion/clip.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::gps {

struct JointLimits {
  // Per joint, per rotation-vector component, radians. Joint 0 (the root orientation) is
  // never limited. Default: unbounded (±π covers every rotation vector).
  std::array<math::Vec3, kCanonicalJointCount> lower, upper;
  JointLimits();
};

inline constexpr float kJointLimitRelaxRadians = 0.17453293f;  // ±10°, the paper's relaxation

// Bounds = the per-component min/max over every frame of `clips` (canonical skeleton),
// widened by `relax` on both sides. ROAM_ERROR_INVALID_ARGUMENT for no frames, a clip on
// another skeleton, or a negative / non-finite relax.
Status ComputeJointLimits(std::span<const Clip* const> clips, float relax, JointLimits* out);

// Σ_{j≥1} Σ_axis (excess beyond the bound)², and its gradient added into
// rotation_gradients (dE/dθ_j, before λ_a). No allocation.
float JointLimitPenalty(const JointLimits& limits, std::span<const math::Vec3> rotations,
                        std::span<math::Vec3> rotation_gradients);

// The pose with its root moved to the origin and its root rotation removed: what E_r
// compares (F(P_c) in the paper). `rotations` are the local rotation vectors.
void CanonicalJointPositions(std::span<const math::Vec3> rotations, std::span<math::Vec3> out);

}  // namespace roam::gps
