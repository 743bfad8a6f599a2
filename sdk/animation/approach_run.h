// One character walking up to a goal pose and settling into it, stepped with the runtime's
// jobs (runtime/control) and measured: the paper's Goal PE (minimum hip, hand and mean joint
// error to the goal within the run) and foot skating. Shared by roam-goalcheck --animate,
// the character tests and, later, the evaluator.
#pragma once
#include <array>
#include <span>
#include <vector>

#include "control/character_step.h"
#include "control/interaction.h"
#include "gps/spd_energy.h"

namespace roam::sdk {

struct ApproachOptions {
  math::Vec3 start = math::Vec3::Zero();  // floor
  float start_yaw = 0.0f;
  int frames = 300;
  bool bidirectional_blending = true;
  bool foot_ik = true;
  bool record = false;                    // keep every frame in ApproachResult::frames
};

struct ApproachFrame {
  std::array<math::Quat, kCanonicalJointCount> rotations;
  std::array<math::Vec3, kCanonicalJointCount> positions;
  float contacts[2];
  float blend_weight;
};

struct ApproachResult {
  int approach_frame = -1, settled_frame = -1;  // events (-1: never)
  float hip_pe = 0.0f, hand_pe = 0.0f, avg_pe = 0.0f;  // m, minimum over the run
  float final_hip_error = 0.0f;                          // m, at the last frame
  double skate_sum = 0.0;                                // m/s summed over in-contact foot-frames
  int skate_frames = 0;
  bool finite = true;
  std::vector<ApproachFrame> frames;                     // when options.record
  double MeanSkate() const { return skate_frames ? skate_sum / skate_frames : 0.0; }
};

// The runtime's goal (world joints and rotations, active) from a solved goal pose.
control::Goal GoalFromPose(const gps::SpdPose& pose, lnsm::Action action);

// The paper's Goal PE start (§4 "Goal Distance Error"): 2–4 m from the goal's hips, at an
// azimuth within ±90° of the seat's `front`, facing the hips ±30°. Drawn from `seed`.
struct ApproachStart {
  float distance = 0.0f, azimuth_deg = 0.0f, facing_off_deg = 0.0f;
  math::Vec3 position = math::Vec3::Zero();  // floor
  float yaw = 0.0f;
};
ApproachStart DrawApproachStart(const control::Goal& goal, const math::Vec3& front, uint64_t seed);

// `object_points`: the object's cloud (the lying side). The character starts standing.
Status RunApproach(const lnsm::LnsmModel& model, const control::Goal& goal, std::span<const math::Vec3> object_points,
                   const ApproachOptions& options, ApproachResult* out);

}  // namespace roam::sdk
