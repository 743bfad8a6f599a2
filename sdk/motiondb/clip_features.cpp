#include "motiondb/clip_features.h"

#include <algorithm>

namespace roam::sdk {

using math::Vec3;

std::array<lnsm::TrajectoryKey, lnsm::kKeys> ClipKeys(const LabelledClip& clip, int t) {
  std::array<lnsm::TrajectoryKey, lnsm::kKeys> keys;
  for (int k = 0; k < lnsm::kKeys; ++k) {
    const int f = std::clamp(t + (k - lnsm::kCurrentKey) * lnsm::kKeyStepFrames, 0, clip.FrameCount() - 1);
    keys[k].position = clip.roots[f].position;
    keys[k].direction = clip.roots[f].Facing();
    keys[k].actions = clip.actions[f];
  }
  return keys;
}

std::array<Vec3, lnsm::kJoints> ClipVelocities(const LabelledClip& clip, int t) {
  std::array<Vec3, lnsm::kJoints> v;
  const int prev = std::max(0, t - 1);
  const float fps = clip.clip.fps;
  for (int j = 0; j < lnsm::kJoints; ++j) v[j] = t == prev ? Vec3::Zero() : Vec3((clip.Positions(t)[j] - clip.Positions(prev)[j]) * fps);
  return v;
}

lnsm::GoalView ClipGoal(const LabelledClip& clip, int t) {
  lnsm::GoalView goal;
  if (clip.goal_frame >= 0 && t <= clip.goal_until) {
    goal.positions = std::span<const Vec3>(clip.Positions(clip.goal_frame), lnsm::kJoints);
    goal.action = clip.goal_action;
  }
  return goal;
}

bool WriteClipSample(const LabelledClip& clip, int t, std::span<float> frame_input, std::span<float> goal_input,
                     std::span<float> gating_input, std::span<float> output) {
  if (!HasSample(clip, t)) return false;
  const auto keys = ClipKeys(clip, t);
  const auto next_keys = ClipKeys(clip, t + 1);
  const auto velocities = ClipVelocities(clip, t);
  const auto next_velocities = ClipVelocities(clip, t + 1);
  const lnsm::PoseView pose{{clip.Positions(t), lnsm::kJoints}, {clip.Rotations(t), lnsm::kJoints}, velocities};
  const lnsm::GoalView goal = ClipGoal(clip, t);
  bool ok = lnsm::WriteFrameInput(clip.roots[t], pose, keys, frame_input);
  ok = ok && lnsm::WriteGoalInput(clip.roots[t], keys, goal, goal_input);
  ok = ok && lnsm::WriteGatingInput(clip.phase[t], keys, gating_input);
  lnsm::OutputTarget target;
  target.root = clip.roots[t];
  target.next_root = clip.roots[t + 1];
  target.pose = pose;
  target.next_pose = {{clip.Positions(t + 1), lnsm::kJoints}, {clip.Rotations(t + 1), lnsm::kJoints}, next_velocities};
  target.next_keys = next_keys;
  target.goal = goal;
  target.contacts[0] = clip.contacts[t + 1][0];
  target.contacts[1] = clip.contacts[t + 1][1];
  target.phase_delta = clip.phase_delta[t];
  return ok && lnsm::WriteOutput(target, output);
}

}  // namespace roam::sdk
