// The trajectory a character follows (docs/animation.md §2): 13 keys over +-1 s, the past
// six from the character's own history, the future six a blend of what the network
// predicted and what the host's control asks for (the NSM way: near keys trust the network,
// far keys the control, so the motion stays smooth and still obeys).
#pragma once
#include <array>

#include "control/character_state.h"

namespace roam::control {

using Keys = std::array<lnsm::TrajectoryKey, lnsm::kKeys>;
using FutureKeys = std::array<lnsm::TrajectoryKey, lnsm::kFutureKeys>;

// The network's view of the trajectory now: history, current root, the last future.
Keys AssembleKeys(const CharacterState& state);

// Whether the control asks for walking: above 0.1 m/s, and more than 20 cm from its target.
bool WantsToMove(const Control& control, const lnsm::RootFrame& root);
// The action values the control asks for (one-hot): walk or idle by WantsToMove; sit/lie
// only while a goal of that action is set.
lnsm::ActionValues TargetActions(const Control& control, const Goal& goal, const lnsm::RootFrame& root);

inline constexpr float kArrivalDeceleration = 0.8f;  // m/s^2, how a target is approached
// The motion data walks at up to ~1.8 m/s and never runs: faster requests are walked at this.
inline constexpr float kMaxTrajectorySpeed = 1.8f;

// Where the control would put the six future keys if obeyed exactly, from `root`.
FutureKeys DesiredFuture(const lnsm::RootFrame& root,
                         const Control& control, const Goal& goal);

// Future key k (1..6) = lerp(predicted, desired, ControlWeight(k)).
float ControlWeight(int future_key);
FutureKeys BlendFuture(const FutureKeys& predicted, const FutureKeys& desired);

// The xz part of v, normalised; `fallback` when it has no length.
Vec3 FlatUnit(const Vec3& v, const Vec3& fallback);
// Rotates `from` toward `to` about +Y by the fraction s of the angle between them (a lerp of
// the vectors would pass through zero for a half turn).
Vec3 TurnToward(const Vec3& from, const Vec3& to, float s);

// Moves the history on by one frame, appending `now`.
void PushHistory(const lnsm::TrajectoryKey& now, CharacterState* state);

// Linear blend of two keys (direction renormalised, actions lerped).
lnsm::TrajectoryKey LerpKey(const lnsm::TrajectoryKey& a, const lnsm::TrajectoryKey& b, float t);

}  // namespace roam::control
