#include "motiondb/motion_database.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "motiondb/clip_annotation.h"
#include "motiondb/motion_augment.h"
#include "motiondb/motion_sources.h"

namespace roam::sdk {
namespace {

std::string Fixed(const char* what, float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%s%.2f", what, value);
  return text;
}

// Lift per frame: `height` times the value of the clip's interaction range.
std::vector<float> RangeLift(const ClipAnnotation& a, int frames, float height) {
  std::vector<float> lift(frames, 0.0f);
  for (int f = 0; f < frames; ++f) {
    float v = 0.0f;
    for (const ActionRange& r : a.ranges) v = std::max(v, r.ValueAt(f));
    lift[f] = height * v;
  }
  return lift;
}

// Lift per frame for lying on a raised surface: `height` times how far the hips have come
// down from where the lie range starts to the goal frame, so the body is raised only as it
// lowers onto the surface (the standing part stays on the floor).
std::vector<float> DescentLift(const Clip& clip, const ClipAnnotation& a, float height) {
  const int n = clip.FrameCount();
  std::vector<float> lift(n, 0.0f);
  const float top = clip.root_translations[a.ranges.front().start].y();
  const float bottom = clip.root_translations[a.goal_frame].y();
  if (top - bottom < 0.05f) return RangeLift(a, n, height);
  for (int f = 0; f < n; ++f)
    lift[f] = height * std::clamp((top - clip.root_translations[f].y()) / (top - bottom), 0.0f, 1.0f);
  return lift;
}

struct Variant {
  std::string name;
  Clip clip;
  ClipAnnotation annotation;
};

// Every variant of one source clip (before mirroring): the clip, its time warps, and each of
// those retargeted to every seat height (sit) or raised onto every sofa height (lie).
Status MakeVariants(const MotionDatabaseOptions& o, const Clip& clip, const ClipAnnotation& a, std::vector<Variant>* out) {
  out->push_back({"", clip, a});
  if (!a.HasGoal()) return Status::Ok();
  for (float speed : o.warp_speeds) {
    Variant v{Fixed("warp", speed), {}, TimeWarpAnnotation(a, speed)};
    ROAM_RETURN_IF_ERROR(TimeWarpClip(clip, speed, &v.clip));
    out->push_back(std::move(v));
  }
  const bool sit = std::any_of(a.ranges.begin(), a.ranges.end(), [](const ActionRange& r) { return r.action == lnsm::kSit; });
  const size_t timed = out->size();
  for (size_t base = 0; base < timed; ++base) {
    const Variant b = (*out)[base];  // a copy: push_back below reallocates
    const std::string prefix = b.name.empty() ? "" : b.name + "+";
    if (sit && a.seat_height > 0.0f) {
      for (float h : o.seat_heights) {
        if (std::fabs(h - a.seat_height) < 0.03f) continue;
        Variant v{prefix + Fixed("seat", h), b.clip, b.annotation};
        ROAM_RETURN_IF_ERROR(LiftPelvis(RangeLift(b.annotation, b.clip.FrameCount(), h - a.seat_height), true, &v.clip));
        out->push_back(std::move(v));
      }
    } else if (!sit) {
      for (float h : o.sofa_heights) {
        Variant v{prefix + Fixed("sofa", h), b.clip, b.annotation};
        ROAM_RETURN_IF_ERROR(LiftPelvis(DescentLift(b.clip, b.annotation, h), false, &v.clip));
        out->push_back(std::move(v));
      }
    }
  }
  return Status::Ok();
}

}  // namespace

void ActionMinutes::Add(const LabelledClip& clip) {
  for (const auto& values : clip.actions)
    for (int a = 0; a < lnsm::kActionCount; ++a) minutes[a] += values[a] / clip.clip.fps / 60.0;
}

int MotionDatabase::TotalFrames() const {
  int total = 0;
  for (const LabelledClip& c : clips) total += c.FrameCount();
  return total;
}

Status LoadAnnotatedClip(const MotionSource& source, const std::string& annotation_dir, Clip* clip,
                         ClipAnnotation* annotation) {
  ROAM_RETURN_IF_ERROR(LoadCanonicalClip(source, clip));
  const std::string path = (std::filesystem::path(annotation_dir) / source.dataset / (source.name + ".txt")).string();
  ROAM_RETURN_IF_ERROR(LoadClipAnnotation(path, clip->FrameCount(), annotation));
  CropToAnnotation(clip, annotation);
  return Status::Ok();
}

Status BuildMotionDatabase(const MotionDatabaseOptions& o, MotionDatabase* out, const MotionProgress& progress) {
  std::vector<MotionSource> sources;
  ROAM_RETURN_IF_ERROR(ListMotionSources(o.data_dir, &sources));
  if (o.max_clips_per_dataset > 0) {
    std::vector<MotionSource> kept;
    for (const MotionSource& s : sources) {
      const auto same = std::count_if(kept.begin(), kept.end(), [&](const MotionSource& k) { return k.dataset == s.dataset; });
      if (same < o.max_clips_per_dataset) kept.push_back(s);
    }
    sources.swap(kept);
  }
  MotionDatabase db;
  int bandai_index = 0;
  for (size_t i = 0; i < sources.size(); ++i) {
    const MotionSource& source = sources[i];
    if (progress) progress(static_cast<int>(i), static_cast<int>(sources.size()), source.name);
    Clip clip;
    ClipAnnotation annotation;
    ROAM_RETURN_IF_ERROR(LoadAnnotatedClip(source, o.annotation_dir, &clip, &annotation));
    bool validation = std::find(o.validation_clips.begin(), o.validation_clips.end(), source.name) != o.validation_clips.end();
    if (source.dataset == "bandai") validation = validation || (o.validation_every > 0 && bandai_index++ % o.validation_every == o.validation_every - 1);
    std::vector<Variant> variants;
    ROAM_RETURN_IF_ERROR(MakeVariants(o, clip, annotation, &variants));
    const size_t unmirrored = variants.size();
    for (size_t v = 0; o.mirror && v < unmirrored; ++v) {
      Variant m{variants[v].name.empty() ? "mirror" : variants[v].name + "+mirror", MirrorClip(variants[v].clip),
                variants[v].annotation};
      variants.push_back(std::move(m));
    }
    for (Variant& v : variants) {
      LabelledClip labelled;
      labelled.dataset = source.dataset;
      labelled.name = source.name;
      labelled.variant = v.name;
      labelled.validation = validation;
      labelled.clip = std::move(v.clip);
      Status s = LabelClip(v.annotation, o.labels, &labelled);
      if (!s.ok()) return Status::Error(s.code, source.path + " (" + v.name + "): " + s.message);
      if (v.name.empty()) db.source.Add(labelled);
      db.augmented.Add(labelled);
      db.clips.push_back(std::move(labelled));
    }
    ++db.source_clips;
  }
  if (progress) progress(static_cast<int>(sources.size()), static_cast<int>(sources.size()), "");
  *out = std::move(db);
  return Status::Ok();
}

}  // namespace roam::sdk
