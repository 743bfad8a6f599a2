// The motion database builder (issue 5, docs/motion-database.md): every clip of the shared
// mocap folder on the canonical skeleton at 30 fps, labelled, with the augmentations of the
// scarce sit and lie clips. Deterministic: the same data gives the same database.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "common/status.h"
#include "motiondb/clip_annotation.h"
#include "motiondb/labelled_clip.h"
#include "motiondb/motion_labels.h"
#include "motiondb/motion_sources.h"

namespace roam::sdk {

struct MotionDatabaseOptions {
  std::string data_dir;         // ../shared/data
  std::string annotation_dir;   // sdk/motiondb/annotations
  bool mirror = true;
  std::vector<float> warp_speeds = {0.8f, 1.25f};                // sit and lie clips
  std::vector<float> seat_heights = {0.35f, 0.45f, 0.55f, 0.60f};  // sit clips, IK-refit legs
  std::vector<float> sofa_heights = {0.40f, 0.45f};                // lie clips, pelvis raised
  int max_clips_per_dataset = 0;  // 0: all (a small number builds a quick test database)
  int validation_every = 10;      // every Nth Bandai clip is held out ...
  // ... and these (the bundled demo walk, so the open-loop test runs without ../shared)
  std::vector<std::string> validation_clips = {"111_11", "HDM_tr_lieDownFloor_020_120", "dataset-1_walk_normal_001"};
  LabelOptions labels;
};

// Minutes of each action (sum of its soft values / fps / 60).
struct ActionMinutes {
  double minutes[lnsm::kActionCount] = {0, 0, 0, 0};
  void Add(const LabelledClip& clip);
};

struct MotionDatabase {
  std::vector<LabelledClip> clips;
  ActionMinutes source;     // the clips as recorded
  ActionMinutes augmented;  // everything in `clips`
  int source_clips = 0;
  int TotalFrames() const;
};

// One source clip on the canonical skeleton with its annotation
// (`annotation_dir`/<dataset>/<name>.txt, empty when absent), cropped to the annotation's keep
// range: what the builder, `roam-motiondb --profile` and the tests start from.
Status LoadAnnotatedClip(const MotionSource& source, const std::string& annotation_dir, Clip* clip,
                         ClipAnnotation* annotation);

using MotionProgress = std::function<void(int done, int total, const std::string& clip)>;

Status BuildMotionDatabase(const MotionDatabaseOptions& options, MotionDatabase* out,
                           const MotionProgress& progress = {});

}  // namespace roam::sdk
