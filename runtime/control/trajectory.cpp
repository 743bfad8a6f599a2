#include "control/trajectory.h"

#include <algorithm>
#include <cmath>

namespace roam::control {
namespace {



}  // namespace

Vec3 FlatUnit(const Vec3& v, const Vec3& fallback) {
  const Vec3 flat(v.x(), 0.0f, v.z());
  const float n = flat.norm();
  return n > 1e-6f && std::isfinite(n) ? Vec3(flat / n) : fallback;
}

Vec3 TurnToward(const Vec3& from, const Vec3& to, float s) {
  const float angle = std::atan2(from.cross(to).y(), from.dot(to));
  const float yaw = std::atan2(from.x(), from.z()) + s * angle;
  return Vec3(std::sin(yaw), 0.0f, std::cos(yaw));
}

Keys AssembleKeys(const CharacterState& state) {
  Keys keys;
  for (int k = 0; k < lnsm::kCurrentKey; ++k)
    keys[k] = state.history[kHistoryFrames - 1 - (lnsm::kCurrentKey - k) * lnsm::kKeyStepFrames];
  keys[lnsm::kCurrentKey] = state.history[kHistoryFrames - 1];
  for (int k = 0; k < lnsm::kFutureKeys; ++k) keys[lnsm::kCurrentKey + 1 + k] = state.future[k];
  return keys;
}

bool WantsToMove(const Control& control, const lnsm::RootFrame& root) {
  if (control.speed <= 0.1f) return false;
  if (!control.has_target) return true;
  const Vec3 to = control.target - root.position;
  return Vec3(to.x(), 0.0f, to.z()).norm() > 0.2f;  // within 20 cm: step, do not walk
}

lnsm::ActionValues TargetActions(const Control& control, const Goal& goal, const lnsm::RootFrame& root) {
  lnsm::ActionValues a{};
  if ((control.action == lnsm::kSit || control.action == lnsm::kLie) && goal.active && goal.action == control.action)
    a[control.action] = 1.0f;
  else
    a[WantsToMove(control, root) ? lnsm::kWalk : lnsm::kIdle] = 1.0f;
  return a;
}

lnsm::TrajectoryKey LerpKey(const lnsm::TrajectoryKey& a, const lnsm::TrajectoryKey& b, float t) {
  lnsm::TrajectoryKey k;
  k.position = a.position + t * (b.position - a.position);
  k.direction = FlatUnit(a.direction + t * (b.direction - a.direction), a.direction);
  for (int i = 0; i < lnsm::kActionCount; ++i) k.actions[i] = a.actions[i] + t * (b.actions[i] - a.actions[i]);
  return k;
}

FutureKeys DesiredFuture(const lnsm::RootFrame& root,
                         const Control& control, const Goal& goal) {
  const float speed = std::clamp(control.speed, 0.0f, kMaxTrajectorySpeed);
  const Vec3 move = FlatUnit(control.move_direction, Vec3::Zero()) * speed;
  const Vec3 facing_now = root.Facing();
  const Vec3 facing = FlatUnit(control.facing, facing_now);
  const lnsm::ActionValues target = TargetActions(control, goal, root);
  FutureKeys keys;
  for (int k = 0; k < lnsm::kFutureKeys; ++k) {
    const float s = static_cast<float>(k + 1) / lnsm::kFutureKeys;
    const float seconds = static_cast<float>((k + 1) * lnsm::kKeyStepFrames) / lnsm::kFrameRate;
    if (control.has_target) {
      const Vec3 to(control.target.x() - root.position.x(), 0.0f, control.target.z() - root.position.z());
      // Arrive: never faster than a stop at kArrivalDeceleration allows, never past it.
      const float arrive = std::min(speed, std::sqrt(2.0f * kArrivalDeceleration * to.norm()));
      const float reach = std::min(to.norm(), arrive * seconds);
      keys[k].position = root.position + (to.norm() > 1e-6f ? Vec3(to.normalized() * reach) : Vec3::Zero());
    } else {
      keys[k].position = root.position + move * seconds;
    }
    keys[k].position.y() = 0.0f;
    keys[k].direction = TurnToward(facing_now, facing, s);
    keys[k].actions = target;  // the network sees the change coming, as in the data's soft labels
  }
  return keys;
}

float ControlWeight(int future_key) {
  const float s = static_cast<float>(future_key) / lnsm::kFutureKeys;
  return 1.0f - (1.0f - s) * (1.0f - s);
}

FutureKeys BlendFuture(const FutureKeys& predicted, const FutureKeys& desired) {
  FutureKeys keys;
  for (int k = 0; k < lnsm::kFutureKeys; ++k) keys[k] = LerpKey(predicted[k], desired[k], ControlWeight(k + 1));
  return keys;
}

void PushHistory(const lnsm::TrajectoryKey& now, CharacterState* state) {
  std::move(state->history.begin() + 1, state->history.end(), state->history.begin());
  state->history.back() = now;
}

}  // namespace roam::control
