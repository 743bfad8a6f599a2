// One clip of the motion database: world-space poses on the canonical skeleton at 30 fps
// with every per-frame label the l-NSM trainer reads (docs/motion-database.md).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "lnsm/lnsm_features.h"
#include "motion/clip.h"

namespace roam::sdk {

struct LabelledClip {
  std::string dataset, name;  // source clip
  std::string variant;        // "" original; "mirror", "warp0.80", "seat0.45", "sofa0.42", joined by '+'
  bool validation = false;    // held out (split by source clip)
  Clip clip;                  // canonical skeleton, local rotations (what augmentation edits)

  // Filled by LabelClip from `clip` (+ the annotation):
  std::vector<math::Vec3> positions;  // frame-major world joint positions
  std::vector<math::Quat> rotations;  // frame-major world joint rotations
  std::vector<lnsm::RootFrame> roots;
  std::vector<lnsm::ActionValues> actions;   // soft Idle/Walk/Sit/Lie, sum 1
  std::vector<std::array<float, 2>> contacts;  // left, right foot: 0/1
  std::vector<float> phase;                   // gait phase in [0, 1)
  std::vector<float> phase_delta;             // cycles from this frame to the next
  int goal_frame = -1;                        // settled interaction frame, -1 none
  int goal_until = -1;                        // the goal is active for frames <= goal_until
  lnsm::Action goal_action = lnsm::kSit;

  int FrameCount() const { return clip.FrameCount(); }
  const math::Vec3* Positions(int frame) const { return positions.data() + frame * lnsm::kJoints; }
  const math::Quat* Rotations(int frame) const { return rotations.data() + frame * lnsm::kJoints; }
};

}  // namespace roam::sdk
