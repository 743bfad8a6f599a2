// Automatic per-frame labels (docs/motion-database.md §3): foot contacts from height and
// speed, gait phase from the contact pattern, soft action values from speed and the clip's
// annotation ranges.
#pragma once
#include "common/status.h"
#include "motiondb/clip_annotation.h"
#include "motiondb/labelled_clip.h"

namespace roam::sdk {

struct LabelOptions {
  float contact_height = 0.05f;     // sole point (toe, or ankle minus its rest height) below this
  float contact_speed = 0.40f;      // and horizontal speed below this (m/s)
  float walk_speed_low = 0.10f;     // root speed where Walk starts to rise...
  float walk_speed_high = 0.50f;    // ...and where it reaches 1
  float action_smoothing_s = 0.25f; // half-window of the speed average
  float max_step_gap_s = 1.2f;      // longer without a contact onset: not walking
  float idle_phase_hz = 1.0f;       // phase rate where nothing alternates
};

// Fills positions, rotations, roots, contacts, phase and actions of `clip` from clip.clip and
// `annotation`; sets the goal from annotation.goal_frame.
Status LabelClip(const ClipAnnotation& annotation, const LabelOptions& options, LabelledClip* clip);

}  // namespace roam::sdk
