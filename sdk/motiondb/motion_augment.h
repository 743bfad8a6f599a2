// Augmentations for the scarce interaction clips (docs/motion-database.md §4). Each works on
// local rotations of a canonical-skeleton clip; labels are recomputed afterwards.
#pragma once
#include <span>

#include "common/status.h"
#include "motion/clip.h"

namespace roam::sdk {

// Left/right mirror about the YZ plane: x -> -x, joints swapped with their mirror joint.
Clip MirrorClip(const Clip& clip);

// The clip played `speed` times faster (slerp resampling), still at clip.fps.
Status TimeWarpClip(const Clip& clip, float speed, Clip* out);

// Moves the pelvis up by lift[f] metres per frame (negative: down). With keep_feet, both
// legs are refit by two-bone IK so the ankles stay where they were and the feet keep their
// world orientation (seat-height retargeting); without, the whole body moves (lying on a
// raised surface).
Status LiftPelvis(std::span<const float> lift, bool keep_feet, Clip* clip);

}  // namespace roam::sdk
