// Per-clip action annotations (sdk/motiondb/annotations/<dataset>/<clip>.txt), written by
// hand from each clip's profile (`roam-motiondb --profile CLIP`) and committed beside the
// builder. Frames count at the runtime rate (30 fps) after retargeting. Format, one item a line,
// `#` starts a comment:
//   sit START FULL [RELEASE END]   value 0 before START, ramps to 1 at FULL, stays 1 until
//   lie START FULL [RELEASE END]   RELEASE, ramps back to 0 at END (no RELEASE: 1 to the end)
//   goal FRAME                     the settled interaction frame: the clip's goal pose
//   seat HEIGHT                    the seat height of the recording, metres (sit clips)
//   keep FIRST LAST                only these frames enter the database (CMU's first frame
//                                  is a T-pose); all frame numbers count in the whole clip
// A clip without a file is locomotion/idle only (walk vs idle is derived from its speed).
#pragma once
#include <string>
#include <vector>

#include "common/status.h"
#include "lnsm/lnsm_features.h"
#include "motion/clip.h"

namespace roam::sdk {

struct ActionRange {
  lnsm::Action action = lnsm::kSit;
  int start = 0, full = 0;
  int release = -1, end = -1;  // -1: the action holds to the end of the clip
  float ValueAt(int frame) const;
  int HoldEnd(int frame_count) const { return release < 0 ? frame_count - 1 : release; }
};

struct ClipAnnotation {
  std::vector<ActionRange> ranges;
  int goal_frame = -1;       // -1: no interaction goal
  float seat_height = 0.0f;  // 0: unknown
  int keep_first = 0, keep_last = -1;  // -1: to the end
  bool HasGoal() const { return goal_frame >= 0; }
};

// ROAM_ERROR_PARSE with the line number for anything malformed (unknown item, frames out of
// order, FULL before START, a goal outside the clip).
Status ParseClipAnnotation(const std::string& text, int frame_count, ClipAnnotation* out);
// Missing file: an empty annotation and OK.
Status LoadClipAnnotation(const std::string& path, int frame_count, ClipAnnotation* out);

// Crops `clip` to the annotation's keep range and renumbers the annotation's frames to match.
void CropToAnnotation(Clip* clip, ClipAnnotation* a);

// The same annotation on a clip played `speed` times faster (frames scaled by 1 / speed).
ClipAnnotation TimeWarpAnnotation(const ClipAnnotation& a, float speed);

}  // namespace roam::sdk
