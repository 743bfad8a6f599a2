// Training samples from a labelled clip, through the runtime's feature writers
// (runtime/lnsm/lnsm_features.h): what the trainer learns and the runtime feeds are built by
// the same code.
#pragma once
#include <array>
#include <span>

#include "lnsm/lnsm_features.h"
#include "motiondb/labelled_clip.h"

namespace roam::sdk {

// Frames t with a previous and a next frame: 1 .. FrameCount() - 2.
inline bool HasSample(const LabelledClip& clip, int t) { return t >= 1 && t + 1 < clip.FrameCount(); }

// The 13 keys centred on frame t (indices clamped to the clip).
std::array<lnsm::TrajectoryKey, lnsm::kKeys> ClipKeys(const LabelledClip& clip, int t);

// Joint velocities at frame t (backward difference, m/s).
std::array<math::Vec3, lnsm::kJoints> ClipVelocities(const LabelledClip& clip, int t);

// The goal of frame t: the clip's goal pose while t <= goal_until, else inactive.
lnsm::GoalView ClipGoal(const LabelledClip& clip, int t);

// One sample: frame input, goal input, gating input and the target output of t -> t+1.
// Spans must have the sizes of lnsm_features.h; false when they do not or t has no sample.
bool WriteClipSample(const LabelledClip& clip, int t, std::span<float> frame_input, std::span<float> goal_input,
                     std::span<float> gating_input, std::span<float> output);

}  // namespace roam::sdk
