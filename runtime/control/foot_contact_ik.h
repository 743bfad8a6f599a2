// Foot-contact IK (docs/animation.md §4): while the network predicts a foot on the ground,
// that foot's ankle is held where it touched down and the leg is bent to reach it by two-bone
// IK; the hold fades in over 3 frames and out over 6 when contact ends, so it never pops.
// The authors' Unity code clamps the lock weight to 1 - contact and so never locks; here a
// locked foot stays put to the millimetre. A toe clamp keeps the sole above the floor.
#pragma once
#include <span>

#include "control/character_state.h"

namespace roam::control {

struct FootIkSettings {
  float lock_above = 0.5f;       // contact probability that locks a foot
  float release_below = 0.35f;   // ... and that releases it (hysteresis)
  float max_slip = 0.15f;        // a lock further than this from the prediction lets go (m)
  float max_reach = 0.98f;       // ... and one the leg cannot reach (fraction of its length)
  float fade_in_frames = 3.0f;
  float fade_out_frames = 6.0f;
};

// Updates both locks from `contacts` and bends the legs of the pose in place. `previous`
// holds last frame's output joints (where a new lock lands), `influence` scales every lock
// (1 - the goal blending weight: the goal pose decides where its feet are).
struct FootContactIkJob {
  FootIkSettings settings;
  const float* contacts = nullptr;            // left, right
  std::span<const Vec3> previous_positions;   // kJoints, last frame's output
  float influence = 1.0f;
  std::span<FootLock> locks;                  // 2, updated
  std::span<Quat> world_rotations;            // kJoints, in/out
  std::span<Vec3> world_positions;            // kJoints, in/out
  bool Run() const;
};

// The sole's lowest point above the floor (ankle minus its rest height, or the toe).
float SoleHeight(std::span<const Vec3> positions, int side);

}  // namespace roam::control
