// Is a goal pose physically stable on its object? (paper, supplementary "Quantitative
// Ablation": a humanoid with the skeleton's degrees of freedom simulated for 1 s at 240 Hz,
// drift measured before and after.) A ragdoll of the canonical capsule body
// (gps/body_capsules.h) is placed in the pose on the object's triangle mesh (a static Bullet
// triangle mesh) above a floor plane; a well-supported pose stays put and an unsupported or
// penetrating one slides, falls or is pushed out. The drift is how far each joint moved.
//
// The ragdoll: one rigid body per joint with children, a capsule per child bone (radius the
// mean of its two joints' radii, at least 2 cm, so the head and hands have volume) plus, per
// foot, a sole capsule from a heel 5 cm behind the ankle to the toe joint (the skeleton has no
// heel; without it an upright stance tips backwards). Its parts collide only with the floor
// and the object. Every joint is a ball joint whose three servos drive the pose's own relative
// orientation with a torque of at most stiffness·|angle| + damping·|angular velocity|, both
// per kg of the body below the joint: a PD spring that, being a velocity servo, cannot
// overshoot or blow up on the light hands at 240 Hz. At the defaults the body keeps its shape
// (a standing or seated pose drifts ~2 mm in 1 s), so the measure tests support and balance.
//
// Thread safety: every call builds and frees its own Bullet world; call from any thread.
#pragma once
#include <array>
#include <span>

#include "common/status.h"
#include "geometry/mesh.h"
#include "math/types.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::sdk {

struct PhysicsOptions {
  float seconds = 1.0f;
  int rate_hz = 240;               // fixed steps of 1 / rate_hz, no substeps
  float floor = 0.0f;              // y of the floor plane
  float density = 1000.0f;         // kg/m³ of the capsules (the 1.73 m body weighs ~78 kg)
  float joint_stiffness = 0.0f;    // N·m/rad per kg of the body below the joint; 0: the default, 2000
  float joint_damping = 0.0f;      // N·m·s/rad per kg of the body below the joint; 0: the default, 20
};

struct PhysicsResult {
  // Metres, |after − before| per joint; +infinity for a joint whose body left the finite
  // numbers (the simulation blew up: not seen at 30–2000 Hz for poses that do not start inside
  // the object; a pose starting deep inside it is flung, drifting metres).
  std::array<float, kCanonicalJointCount> joint_drift{};
  float mean_drift = 0.0f;                                // over the joints
  float max_drift = 0.0f;
  float body_mass = 0.0f;                                 // kg
};

// `joint_positions`: the pose's world joint positions (kCanonicalJointCount of them, from
// FK). `object`: the seat's mesh in the same world frame, may be empty (floor only).
// ROAM_ERROR_INVALID_ARGUMENT for a null `out`, a wrong count, non-finite positions, seconds
// or density that are not positive, rate_hz outside [1, 10000], negative stiffness or damping,
// or a malformed mesh (index count not a multiple of 3, an index out of range, a non-finite
// vertex). A blown-up simulation is still ROAM_OK, with infinite drifts (above). Runs
// round(seconds · rate_hz) fixed steps; ~30 ms for 1 s at 240 Hz. Deterministic: the same input
// gives the same result bit for bit.
Status SimulateGoalPose(const TriangleMesh& object, std::span<const math::Vec3> joint_positions, const PhysicsOptions& options,
                        PhysicsResult* out);

}  // namespace roam::sdk
