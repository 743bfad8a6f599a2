// The l-NSM feature layout: the one definition of every input and output vector, used by the
// database builder and trainer (sdk/) and by the runtime step alike (docs/lnsm.md §2).
//
// All quantities are expressed in a character root frame: on the floor under the hips,
// facing the torso normal (left hip/shoulder on +X, forward +Z). 13 trajectory keys cover
// ±1 s around the current frame (key 6), one key every 5 frames at 30 fps.
#pragma once
#include <array>
#include <span>

#include "math/types.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::lnsm {

enum Action : int { kIdle = 0, kWalk, kSit, kLie, kActionCount };
using ActionValues = std::array<float, kActionCount>;

inline constexpr int kJoints = kCanonicalJointCount;  // 27
inline constexpr int kKeys = 13;
inline constexpr int kCurrentKey = 6;
inline constexpr int kFutureKeys = kKeys - kCurrentKey - 1;  // 6
inline constexpr int kKeyStepFrames = 5;                     // at ROAM_RUNTIME_FPS (30)
inline constexpr float kFrameRate = 30.0f;

// Frame input: per joint position, forward (local +Z), up (local +Y), velocity (m/s), then
// per key xz position, xz direction and the 4 action values.
inline constexpr int kJointFeatures = 12;
inline constexpr int kKeyFeatures = 8;
inline constexpr int kFrameInputSize = kJoints * kJointFeatures + kKeys * kKeyFeatures;  // 428
// Goal input: goal joint positions (zero when not interacting), then per key the goal's
// root position (3) and facing (3) in that key's frame and the goal action one-hot (4).
inline constexpr int kGoalKeyFeatures = 10;
inline constexpr int kGoalInputSize = kJoints * 3 + kKeys * kGoalKeyFeatures;  // 211
// Gating input: per key and action, action value x (sin, cos) of the gait phase.
inline constexpr int kGatingInputSize = kKeys * kActionCount * 2;  // 104

// Output, in this order (offsets below).
inline constexpr int kOutRootDelta = 0;                                   // dx, dz, dyaw of the next root in this root
// Next pose, 12 per joint in the next root frame, as the change from this frame's pose block
// (the frame input's first block): one-step changes are a few cm while the features span
// metres, so a residual lets the normalised loss see them.
inline constexpr int kOutPose = kOutRootDelta + 3;
inline constexpr int kOutInversePose = kOutPose + kJoints * kJointFeatures;  // next positions in the goal-joint frames
inline constexpr int kOutTrajectory = kOutInversePose + kJoints * 3;      // 6 future keys x 8, next root frame
inline constexpr int kOutInverseTrajectory = kOutTrajectory + kFutureKeys * kKeyFeatures;  // 6 x (pos 2, dir 2), goal frame
inline constexpr int kOutGoal = kOutInverseTrajectory + kFutureKeys * 4;  // the next frame's goal key features (13 x 10)
inline constexpr int kOutContacts = kOutGoal + kKeys * kGoalKeyFeatures;  // left, right foot
inline constexpr int kOutPhaseDelta = kOutContacts + 2;                   // phase advance in cycles per frame
inline constexpr int kOutputSize = kOutPhaseDelta + 1;                    // 613

// A frame on the floor: position (y = 0) and yaw about +Y (facing = (sin yaw, 0, cos yaw)).
struct RootFrame {
  math::Vec3 position = math::Vec3::Zero();
  float yaw = 0.0f;
  math::Vec3 Facing() const;
  math::Vec3 ToLocal(const math::Vec3& world_point) const;
  math::Vec3 ToLocalDirection(const math::Vec3& world_direction) const;
  math::Vec3 ToWorld(const math::Vec3& local_point) const;
  math::Vec3 ToWorldDirection(const math::Vec3& local_direction) const;
};

// Under the hips, facing the normal of the torso plane (hip line + shoulder line x up).
RootFrame RootFrameFromPose(std::span<const math::Vec3> world_positions);

// One trajectory key in world space: root position and facing on the floor, action values.
struct TrajectoryKey {
  math::Vec3 position = math::Vec3::Zero();
  math::Vec3 direction = math::Vec3::UnitZ();
  ActionValues actions{};
};

// A character pose in world space: per joint position, rotation and velocity (m/s).
struct PoseView {
  std::span<const math::Vec3> positions;
  std::span<const math::Quat> rotations;
  std::span<const math::Vec3> velocities;
};

// The goal pose of an interaction: world joint positions and the action it performs.
// Its root frame (RootFrameFromPose) orients every goal-joint frame.
struct GoalView {
  std::span<const math::Vec3> positions;  // kJoints; empty: not interacting
  Action action = kSit;
  bool Active() const { return positions.size() == static_cast<size_t>(kJoints); }
};

// Writers: `out` must have exactly the size named by the function; false otherwise.
bool WriteFrameInput(const RootFrame& root, const PoseView& pose, std::span<const TrajectoryKey> keys,
                     std::span<float> out);
// Goal joint positions in `root`, goal key features per key (zeros when the goal is inactive).
bool WriteGoalInput(const RootFrame& root, std::span<const TrajectoryKey> keys, const GoalView& goal,
                    std::span<float> out);
// The per-key goal part alone (kKeys x kGoalKeyFeatures): also the kOutGoal output block.
bool WriteGoalKeys(std::span<const TrajectoryKey> keys, const GoalView& goal, std::span<float> out);
bool WriteGatingInput(float phase, std::span<const TrajectoryKey> keys, std::span<float> out);

// The training target of frame t -> t+1. `next_keys` are the keys of frame t+1 (only the
// future ones are written), `next_pose` the pose at t+1.
struct OutputTarget {
  RootFrame root;       // frame t
  RootFrame next_root;  // frame t+1
  PoseView pose;        // the pose at t (kOutPose is relative to it)
  PoseView next_pose;
  std::span<const TrajectoryKey> next_keys;  // kKeys, centred on t+1
  GoalView goal;
  float contacts[2] = {0.0f, 0.0f};
  float phase_delta = 0.0f;
};
bool WriteOutput(const OutputTarget& target, std::span<float> out);

// What one network output means in world space.
struct DecodedOutput {
  RootFrame next_root;
  std::array<math::Vec3, kJoints> positions, forwards, ups, velocities;
  std::array<math::Vec3, kJoints> inverse_positions;  // through the goal-joint frames (if a goal)
  std::array<TrajectoryKey, kFutureKeys> future_keys;
  float contacts[2] = {0.0f, 0.0f};
  float phase_delta = 0.0f;
};
// `root` is the frame the output was produced in, `frame_input` the frame input it was produced
// from, `goal` as given to the input (may be inactive).
bool DecodeOutput(const RootFrame& root, const GoalView& goal, std::span<const float> frame_input,
                  std::span<const float> output, DecodedOutput* out);

// Joint world positions back from a frame input (the inverse of WriteFrameInput's first block).
bool DecodeFrameInputPositions(const RootFrame& root, std::span<const float> input,
                               std::span<math::Vec3> world_positions);

}  // namespace roam::lnsm
