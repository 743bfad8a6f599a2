#include "motiondb/clip_annotation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/file_io.h"

namespace roam::sdk {
namespace {

float Ramp(int frame, int from, int to) {
  if (to <= from) return frame >= to ? 1.0f : 0.0f;
  return std::clamp(static_cast<float>(frame - from) / static_cast<float>(to - from), 0.0f, 1.0f);
}

Status LineError(int line, const std::string& what) {
  return Status::Error(ROAM_ERROR_PARSE, "annotation line " + std::to_string(line) + ": " + what);
}

}  // namespace

float ActionRange::ValueAt(int frame) const {
  if (frame < start) return 0.0f;
  if (frame < full) return Ramp(frame, start, full);
  if (release < 0 || frame <= release) return 1.0f;
  return 1.0f - Ramp(frame, release, end);
}

Status ParseClipAnnotation(const std::string& text, int frame_count, ClipAnnotation* out) {
  ClipAnnotation a;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string item;
    if (!(words >> item)) continue;
    if (item == "sit" || item == "lie") {
      ActionRange r;
      r.action = item == "sit" ? lnsm::kSit : lnsm::kLie;
      if (!(words >> r.start >> r.full)) return LineError(number, "expected START FULL");
      if (words >> r.release) {
        if (!(words >> r.end)) return LineError(number, "RELEASE without END");
      }
      const bool ordered = 0 <= r.start && r.start <= r.full && r.full < frame_count &&
                           (r.release < 0 || (r.full <= r.release && r.release <= r.end && r.end < frame_count));
      if (!ordered) return LineError(number, "frames out of order or outside the clip (" + std::to_string(frame_count) + " frames)");
      a.ranges.push_back(r);
    } else if (item == "goal") {
      if (!(words >> a.goal_frame) || a.goal_frame < 0 || a.goal_frame >= frame_count)
        return LineError(number, "goal frame missing or outside the clip");
    } else if (item == "seat") {
      if (!(words >> a.seat_height) || !(a.seat_height > 0.1f && a.seat_height < 1.0f))
        return LineError(number, "seat height must be in (0.1, 1) m");
    } else if (item == "keep") {
      if (!(words >> a.keep_first >> a.keep_last) || a.keep_first < 0 || a.keep_last >= frame_count ||
          a.keep_last - a.keep_first < 2)
        return LineError(number, "keep range must be FIRST LAST inside the clip, 3 frames or more");
    } else {
      return LineError(number, "unknown item '" + item + "'");
    }
    std::string extra;
    if (words >> extra) return LineError(number, "unexpected '" + extra + "'");
  }
  if (a.HasGoal() && a.ranges.empty()) return LineError(number, "a goal without a sit or lie range");
  *out = std::move(a);
  return Status::Ok();
}

Status LoadClipAnnotation(const std::string& path, int frame_count, ClipAnnotation* out) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *out = ClipAnnotation{};
    return Status::Ok();
  }
  std::string text;
  ROAM_RETURN_IF_ERROR(io::ReadWholeFile(path, &text));
  Status s = ParseClipAnnotation(text, frame_count, out);
  if (!s.ok()) s.message = path + ": " + s.message;
  return s;
}

void CropToAnnotation(Clip* clip, ClipAnnotation* a) {
  const int n = clip->FrameCount();
  const int first = std::clamp(a->keep_first, 0, n - 1);
  const int last = a->keep_last < 0 ? n - 1 : std::clamp(a->keep_last, first, n - 1);
  const int joints = clip->skeleton.JointCount();
  if (first > 0 || last < n - 1) {
    auto crop = [&](auto& v, int per_frame) {
      if (v.empty()) return;
      v.erase(v.begin() + static_cast<ptrdiff_t>(last + 1) * per_frame, v.end());
      v.erase(v.begin(), v.begin() + static_cast<ptrdiff_t>(first) * per_frame);
    };
    crop(clip->root_translations, 1);
    crop(clip->local_rotations, joints);
    crop(clip->local_translations, joints);
  }
  const int count = last - first + 1;
  auto shift = [&](int f) { return f < 0 ? f : std::clamp(f - first, 0, count - 1); };
  for (ActionRange& r : a->ranges) r.start = shift(r.start), r.full = shift(r.full), r.release = shift(r.release), r.end = shift(r.end);
  a->goal_frame = shift(a->goal_frame);
  a->keep_first = 0;
  a->keep_last = -1;
}

ClipAnnotation TimeWarpAnnotation(const ClipAnnotation& a, float speed) {
  auto scale = [speed](int f) { return f < 0 ? f : static_cast<int>(std::lround(f / speed)); };
  ClipAnnotation w = a;
  for (ActionRange& r : w.ranges) r.start = scale(r.start), r.full = scale(r.full), r.release = scale(r.release), r.end = scale(r.end);
  w.goal_frame = scale(a.goal_frame);
  return w;
}

}  // namespace roam::sdk
