// The state one animated character carries from frame to frame (docs/animation.md §1): its
// world pose, root frame, trajectory history and prediction, gait phase, foot locks and goal.
// Fixed-size arrays only, so stepping a character never touches the heap.
#pragma once
#include <array>

#include "lnsm/lnsm_features.h"

namespace roam::control {

using math::Quat;
using math::Vec3;

// Frames of root history the past trajectory keys need (6 keys, 5 frames apart) plus now.
inline constexpr int kHistoryFrames = lnsm::kCurrentKey * lnsm::kKeyStepFrames + 1;  // 31

// What the host asks for at the low level (roam_character_set_control).
struct Control {
  Vec3 move_direction = Vec3::Zero();  // xz, world; normalised internally
  float speed = 0.0f;                  // m/s
  Vec3 facing = Vec3::UnitZ();         // xz, world
  lnsm::Action action = lnsm::kIdle;   // kIdle / kWalk follow from speed; kSit / kLie need a goal
  // Optional arrival point: the trajectory heads there at `speed` and stops on it instead of
  // running on at constant velocity (the high-level mode walks to its targets this way).
  bool has_target = false;
  Vec3 target = Vec3::Zero();
};

// A foot held in place while the network says it touches the ground.
struct FootLock {
  bool locked = false;
  Vec3 position = Vec3::Zero();  // ankle, world
  float weight = 0.0f;           // 0 free .. 1 fully locked (ramps, so locking never pops)
};

// The goal pose of an interaction, copied in (roam_character_set_goal).
struct Goal {
  bool active = false;
  lnsm::Action action = lnsm::kSit;
  std::array<Vec3, lnsm::kJoints> positions{};
  std::array<Quat, lnsm::kJoints> rotations{};
  Goal() {  // Eigen types are not zeroed by value-initialisation
    positions.fill(Vec3::Zero());
    rotations.fill(Quat::Identity());
  }
  lnsm::GoalView View() const {
    lnsm::GoalView v;
    if (active) v.positions = positions;
    v.action = action;
    return v;
  }
};

struct CharacterState {
  std::array<Vec3, lnsm::kJoints> positions{}, velocities{};  // world, m and m/s
  std::array<Quat, lnsm::kJoints> rotations{};                // world
  lnsm::RootFrame root;
  float phase = 0.0f;
  lnsm::ActionValues actions{1.0f, 0.0f, 0.0f, 0.0f};          // the current key's, sum 1
  std::array<lnsm::TrajectoryKey, kHistoryFrames> history{};  // [kHistoryFrames-1] is now
  std::array<lnsm::TrajectoryKey, lnsm::kFutureKeys> future{};  // last blended prediction
  std::array<FootLock, 2> feet{};
  float contacts[2] = {1.0f, 1.0f};
  float blend_weight = 0.0f;   // the last bidirectional blending weight w
  float goal_distance = 0.0f;  // the last mean joint distance d to the goal (m)
  Goal goal;
  Control control;
  bool holding = false;         // standing still, held at `hold`
  Vec3 hold = Vec3::Zero();
  uint64_t frame = 0;
  CharacterState() {
    positions.fill(Vec3::Zero());
    velocities.fill(Vec3::Zero());
    rotations.fill(Quat::Identity());
  }
};

// The canonical skeleton standing at `root`, arms lowered from the T-pose (the network has
// seen no T-pose; it settles this stance into its own idle within a few frames).
void ResetCharacter(const lnsm::RootFrame& root, CharacterState* state);

}  // namespace roam::control
