#include "lnsm/lnsm_features.h"

#include <cmath>

#include "math/rotation.h"

namespace roam::lnsm {
namespace {

using math::Quat;
using math::Vec3;

float YawOf(const Vec3& facing) { return std::atan2(facing.x(), facing.z()); }

void Put3(const Vec3& v, float* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

Vec3 Get3(const float* in) { return Vec3(in[0], in[1], in[2]); }

// Key features (xz position, xz direction, actions) in `frame`.
void PutKey(const RootFrame& frame, const TrajectoryKey& key, float* out) {
  const Vec3 p = frame.ToLocal(key.position);
  const Vec3 d = frame.ToLocalDirection(key.direction);
  out[0] = p.x();
  out[1] = p.z();
  out[2] = d.x();
  out[3] = d.z();
  for (int a = 0; a < kActionCount; ++a) out[4 + a] = key.actions[a];
}

bool HasAllJoints(const PoseView& pose) {
  const size_t n = static_cast<size_t>(kJoints);
  return pose.positions.size() == n && pose.rotations.size() == n && pose.velocities.size() == n;
}

// One joint's 12 features (position, forward, up, velocity) in `frame`.
void PutJoint(const RootFrame& frame, const PoseView& pose, int j, float* out) {
  Put3(frame.ToLocal(pose.positions[j]), out);
  Put3(frame.ToLocalDirection(pose.rotations[j] * Vec3::UnitZ()), out + 3);
  Put3(frame.ToLocalDirection(pose.rotations[j] * Vec3::UnitY()), out + 6);
  Put3(frame.ToLocalDirection(pose.velocities[j]), out + 9);
}

RootFrame KeyFrame(const TrajectoryKey& key) {
  RootFrame frame;
  frame.position = Vec3(key.position.x(), 0.0f, key.position.z());
  frame.yaw = YawOf(key.direction);
  return frame;
}

}  // namespace

Vec3 RootFrame::Facing() const { return Vec3(std::sin(yaw), 0.0f, std::cos(yaw)); }

Vec3 RootFrame::ToLocalDirection(const Vec3& d) const {
  const float c = std::cos(yaw), s = std::sin(yaw);
  // Inverse of a rotation by yaw about +Y.
  return Vec3(c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z());
}

Vec3 RootFrame::ToWorldDirection(const Vec3& d) const {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * d.x() + s * d.z(), d.y(), -s * d.x() + c * d.z());
}

Vec3 RootFrame::ToLocal(const Vec3& p) const { return ToLocalDirection(p - position); }
Vec3 RootFrame::ToWorld(const Vec3& p) const { return position + ToWorldDirection(p); }

RootFrame RootFrameFromPose(std::span<const Vec3> p) {
  RootFrame frame;
  if (p.size() < static_cast<size_t>(kJoints)) return frame;
  const Vec3 across = (p[kLeftUpLeg] - p[kRightUpLeg]) + (p[kLeftArm] - p[kRightArm]);
  Vec3 forward = across.cross(Vec3::UnitY());  // X x Y = Z for a body facing +Z
  forward.y() = 0.0f;
  frame.position = Vec3(p[kHips].x(), 0.0f, p[kHips].z());
  frame.yaw = forward.squaredNorm() > 1e-12f ? YawOf(forward) : 0.0f;
  return frame;
}

bool WriteFrameInput(const RootFrame& root, const PoseView& pose, std::span<const TrajectoryKey> keys,
                     std::span<float> out) {
  if (out.size() != static_cast<size_t>(kFrameInputSize) || keys.size() != static_cast<size_t>(kKeys) || !HasAllJoints(pose))
    return false;
  float* o = out.data();
  for (int j = 0; j < kJoints; ++j, o += kJointFeatures) PutJoint(root, pose, j, o);
  for (int k = 0; k < kKeys; ++k, o += kKeyFeatures) PutKey(root, keys[k], o);
  return true;
}

bool WriteGoalKeys(std::span<const TrajectoryKey> keys, const GoalView& goal, std::span<float> out) {
  if (out.size() != static_cast<size_t>(kKeys * kGoalKeyFeatures) || keys.size() != static_cast<size_t>(kKeys))
    return false;
  std::fill(out.begin(), out.end(), 0.0f);
  if (!goal.Active()) return true;
  const RootFrame goal_root = RootFrameFromPose(goal.positions);
  for (int k = 0; k < kKeys; ++k) {
    const RootFrame key = KeyFrame(keys[k]);
    float* o = out.data() + k * kGoalKeyFeatures;
    Put3(key.ToLocal(goal.positions[kHips]), o);
    Put3(key.ToLocalDirection(goal_root.Facing()), o + 3);
    o[6 + goal.action] = 1.0f;
  }
  return true;
}

bool WriteGoalInput(const RootFrame& root, std::span<const TrajectoryKey> keys, const GoalView& goal,
                    std::span<float> out) {
  if (out.size() != static_cast<size_t>(kGoalInputSize)) return false;
  for (int j = 0; j < kJoints; ++j) {
    const Vec3 p = goal.Active() ? root.ToLocal(goal.positions[j]) : Vec3::Zero();
    Put3(p, out.data() + 3 * j);
  }
  return WriteGoalKeys(keys, goal, out.subspan(kJoints * 3));
}

bool WriteGatingInput(float phase, std::span<const TrajectoryKey> keys, std::span<float> out) {
  if (out.size() != static_cast<size_t>(kGatingInputSize) || keys.size() != static_cast<size_t>(kKeys)) return false;
  const float s = std::sin(2.0f * math::kPi * phase), c = std::cos(2.0f * math::kPi * phase);
  for (int k = 0; k < kKeys; ++k) {
    for (int a = 0; a < kActionCount; ++a) {
      out[(k * kActionCount + a) * 2] = keys[k].actions[a] * s;
      out[(k * kActionCount + a) * 2 + 1] = keys[k].actions[a] * c;
    }
  }
  return true;
}

bool WriteOutput(const OutputTarget& t, std::span<float> out) {
  if (out.size() != static_cast<size_t>(kOutputSize) || t.next_keys.size() != static_cast<size_t>(kKeys) ||
      !HasAllJoints(t.pose) || !HasAllJoints(t.next_pose))
    return false;
  float* o = out.data();
  const Vec3 delta = t.root.ToLocal(t.next_root.position);
  o[kOutRootDelta] = delta.x();
  o[kOutRootDelta + 1] = delta.z();
  o[kOutRootDelta + 2] = math::WrapAngle(t.next_root.yaw - t.root.yaw);
  for (int j = 0; j < kJoints; ++j) {
    float* q = o + kOutPose + j * kJointFeatures;
    float now[kJointFeatures];
    PutJoint(t.next_root, t.next_pose, j, q);
    PutJoint(t.root, t.pose, j, now);  // the residual's base: this frame's input block
    for (int k = 0; k < kJointFeatures; ++k) q[k] -= now[k];
  }
  const bool goal = t.goal.Active();
  const RootFrame goal_root = goal ? RootFrameFromPose(t.goal.positions) : RootFrame{};
  for (int j = 0; j < kJoints; ++j) {
    const Vec3 p = goal ? goal_root.ToLocalDirection(t.next_pose.positions[j] - t.goal.positions[j]) : Vec3::Zero();
    Put3(p, o + kOutInversePose + 3 * j);
  }
  for (int k = 0; k < kFutureKeys; ++k) {
    const TrajectoryKey& key = t.next_keys[kCurrentKey + 1 + k];
    PutKey(t.next_root, key, o + kOutTrajectory + k * kKeyFeatures);
    float* q = o + kOutInverseTrajectory + 4 * k;
    if (goal) {
      const Vec3 p = goal_root.ToLocal(key.position), d = goal_root.ToLocalDirection(key.direction);
      q[0] = p.x(), q[1] = p.z(), q[2] = d.x(), q[3] = d.z();
    } else {
      q[0] = q[1] = q[2] = q[3] = 0.0f;
    }
  }
  WriteGoalKeys(t.next_keys, t.goal, out.subspan(kOutGoal, kKeys * kGoalKeyFeatures));
  o[kOutContacts] = t.contacts[0];
  o[kOutContacts + 1] = t.contacts[1];
  o[kOutPhaseDelta] = t.phase_delta;
  return true;
}

bool DecodeOutput(const RootFrame& root, const GoalView& goal, std::span<const float> frame_input,
                  std::span<const float> output, DecodedOutput* out) {
  if (output.size() != static_cast<size_t>(kOutputSize) || frame_input.size() != static_cast<size_t>(kFrameInputSize) ||
      out == nullptr)
    return false;
  const float* o = output.data();
  out->next_root.position = root.ToWorld(Vec3(o[kOutRootDelta], 0.0f, o[kOutRootDelta + 1]));
  out->next_root.position.y() = 0.0f;
  out->next_root.yaw = math::WrapAngle(root.yaw + o[kOutRootDelta + 2]);
  const RootFrame& next = out->next_root;
  for (int j = 0; j < kJoints; ++j) {
    float q[kJointFeatures];
    for (int k = 0; k < kJointFeatures; ++k) q[k] = o[kOutPose + j * kJointFeatures + k] + frame_input[j * kJointFeatures + k];
    out->positions[j] = next.ToWorld(Get3(q));
    out->forwards[j] = next.ToWorldDirection(Get3(q + 3));
    out->ups[j] = next.ToWorldDirection(Get3(q + 6));
    out->velocities[j] = next.ToWorldDirection(Get3(q + 9));
  }
  const RootFrame goal_root = goal.Active() ? RootFrameFromPose(goal.positions) : RootFrame{};
  for (int j = 0; j < kJoints; ++j) {
    out->inverse_positions[j] = goal.Active()
                                    ? Vec3(goal.positions[j] + goal_root.ToWorldDirection(Get3(o + kOutInversePose + 3 * j)))
                                    : out->positions[j];
  }
  for (int k = 0; k < kFutureKeys; ++k) {
    const float* q = o + kOutTrajectory + k * kKeyFeatures;
    TrajectoryKey& key = out->future_keys[k];
    key.position = next.ToWorld(Vec3(q[0], 0.0f, q[1]));
    key.position.y() = 0.0f;
    key.direction = next.ToWorldDirection(Vec3(q[2], 0.0f, q[3]));
    for (int a = 0; a < kActionCount; ++a) key.actions[a] = q[4 + a];
  }
  out->contacts[0] = o[kOutContacts];
  out->contacts[1] = o[kOutContacts + 1];
  out->phase_delta = o[kOutPhaseDelta];
  return true;
}

bool DecodeFrameInputPositions(const RootFrame& root, std::span<const float> input, std::span<Vec3> world_positions) {
  if (input.size() != static_cast<size_t>(kFrameInputSize) || world_positions.size() != static_cast<size_t>(kJoints))
    return false;
  for (int j = 0; j < kJoints; ++j) world_positions[j] = root.ToWorld(Get3(input.data() + j * kJointFeatures));
  return true;
}

}  // namespace roam::lnsm
