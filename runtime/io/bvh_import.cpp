#include "io/bvh_import.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <new>
#include <vector>

#include "io/file_io.h"
#include "io/text_reader.h"
#include "math/rotation.h"

namespace roam {
namespace {

using io::EqualsIgnoreCase;

// Where one joint's values sit in a frame line.
struct JointChannels {
  int joint = -1;
  std::array<int, 3> position_slot{-1, -1, -1};  // x, y, z; -1: keeps the OFFSET value
  std::array<int, 3> rotation_slot{-1, -1, -1};  // i-th angle of `order`; -1: angle 0
  math::EulerOrder order = math::EulerOrder::kZXY;
};

class BvhParser {
 public:
  BvhParser(std::string_view text, float scale) : reader_(text), scale_(scale) {}
  Status Parse(Clip* clip);

 private:
  Status ReadHierarchy();
  Status AddJoint(std::string name, int parent, bool end_site, int* joint);
  Status ReadJointStart(int parent, int* joint);
  Status ReadOffset(int joint);
  Status ReadChannels(int joint);
  Status ReadEndSite(int parent);
  Status ReadMotionHeader(int64_t* frames, float* fps);
  Status ReadFrames(int64_t frames, Clip* clip);
  bool StoreFrame(const std::vector<float>& values, int frame, Clip* clip) const;

  Status ExpectKeyword(std::string_view keyword, std::string_view where);
  Status ReadFloatOnLine(std::string_view what, float* value);
  Status Error(std::string_view what) const { return io::ParseErrorAt(reader_.line(), what); }

  io::TextReader reader_;
  float scale_;
  Skeleton skeleton_;
  std::vector<bool> has_offset_, has_channels_;
  std::vector<JointChannels> channels_;  // in declaration order = order of values in a frame
  int values_per_frame_ = 0;
  bool animates_joint_translation_ = false;  // a non-root joint has position channels
};

Status BvhParser::ExpectKeyword(std::string_view keyword, std::string_view where) {
  std::string_view token;
  if (!reader_.Next(&token)) return Error("file ends where " + std::string(keyword) + " was expected " + std::string(where));
  if (!EqualsIgnoreCase(token, keyword)) {
    return Error("expected " + std::string(keyword) + " " + std::string(where) + ", found '" + std::string(token) + "'");
  }
  return Status::Ok();
}

Status BvhParser::ReadFloatOnLine(std::string_view what, float* value) {
  std::string_view token;
  if (!reader_.NextOnLine(&token)) return Error("missing number in " + std::string(what));
  if (!io::ParseFiniteFloat(token, value)) {
    // Appended piecewise: "'" + std::string(...) trips GCC 12's false -Wrestrict (PR 105329).
    std::string message = "'";
    message.append(token).append("' in ").append(what).append(" is not a finite number");
    return Error(message);
  }
  return Status::Ok();
}

Status BvhParser::AddJoint(std::string name, int parent, bool end_site, int* joint) {
  if (skeleton_.JointCount() >= kBvhMaxJoints) {
    return Error("more than " + std::to_string(kBvhMaxJoints) + " joints");
  }
  *joint = skeleton_.AddJoint(std::move(name), parent, math::Vec3::Zero(), end_site);
  has_offset_.push_back(false);
  has_channels_.push_back(false);
  return Status::Ok();
}

// After ROOT or JOINT: the name (on the same line) and the opening brace.
Status BvhParser::ReadJointStart(int parent, int* joint) {
  std::string_view name;
  if (!reader_.NextOnLine(&name) || name == "{") return Error("joint without a name");
  ROAM_RETURN_IF_ERROR(AddJoint(std::string(name), parent, false, joint));
  return ExpectKeyword("{", "after joint " + std::string(name));
}

Status BvhParser::ReadOffset(int joint) {
  if (has_offset_[joint]) return Error("second OFFSET in joint " + skeleton_.joint_names[joint]);
  math::Vec3 offset;
  for (int axis = 0; axis < 3; ++axis) {
    ROAM_RETURN_IF_ERROR(ReadFloatOnLine("the OFFSET of " + skeleton_.joint_names[joint], &offset[axis]));
  }
  skeleton_.rest_offsets[joint] = offset * scale_;
  // A finite value times unit_scale can still overflow (3.4e38 read as centimetres x 100);
  // refuse it rather than put an infinite offset in the skeleton (found by tests/fuzz/fuzz_bvh).
  if (!skeleton_.rest_offsets[joint].allFinite()) return Error("the OFFSET of " + skeleton_.joint_names[joint] + " overflows at this unit scale");
  has_offset_[joint] = true;
  return Status::Ok();
}

Status BvhParser::ReadChannels(int joint) {
  const std::string& name = skeleton_.joint_names[joint];
  if (has_channels_[joint]) return Error("second CHANNELS in joint " + name);
  has_channels_[joint] = true;
  std::string_view token;
  int64_t count = 0;
  if (!reader_.NextOnLine(&token) || !io::ParseInt64(token, &count) || count < 0 || count > 6) {
    return Error("CHANNELS of " + name + " needs a count from 0 to 6");
  }
  JointChannels channels;
  channels.joint = joint;
  std::string rotation_axes;  // e.g. "ZX" before completion to an order
  for (int i = 0; i < count; ++i) {
    if (!reader_.NextOnLine(&token)) {
      return Error("CHANNELS " + std::to_string(count) + " of " + name + " lists only " + std::to_string(i));
    }
    const bool is_position = token.size() == 9 && EqualsIgnoreCase(token.substr(1), "position");
    const bool is_rotation = token.size() == 9 && EqualsIgnoreCase(token.substr(1), "rotation");
    const char axis_char = token.empty() ? '?' : static_cast<char>(token[0] | 0x20);  // lower case
    const int axis = axis_char - 'x';
    if ((!is_position && !is_rotation) || axis < 0 || axis > 2) {
      return Error("unknown channel '" + std::string(token) + "' in " + name);
    }
    const int slot = values_per_frame_ + i;
    if (is_position) {
      if (channels.position_slot[axis] >= 0) return Error("repeated channel " + std::string(token) + " in " + name);
      channels.position_slot[axis] = slot;
      if (joint != 0) animates_joint_translation_ = true;
    } else {
      if (rotation_axes.find(static_cast<char>('X' + axis)) != std::string::npos) {
        return Error("repeated channel " + std::string(token) + " in " + name);
      }
      channels.rotation_slot[rotation_axes.size()] = slot;
      rotation_axes.push_back(static_cast<char>('X' + axis));
    }
  }
  if (reader_.NextOnLine(&token)) return Error("CHANNELS " + std::to_string(count) + " of " + name + " lists more channels");
  // Missing rotation axes get angle 0, so appending them in any order gives the same rotation.
  for (char axis : std::string("XYZ")) {
    if (rotation_axes.find(axis) == std::string::npos) rotation_axes.push_back(axis);
  }
  channels.order = *math::EulerOrderFromString(rotation_axes);  // a permutation by construction
  values_per_frame_ += static_cast<int>(count);
  channels_.push_back(channels);
  return Status::Ok();
}

Status BvhParser::ReadEndSite(int parent) {
  std::string_view token;
  if (!reader_.NextOnLine(&token) || !EqualsIgnoreCase(token, "Site")) return Error("expected 'End Site'");
  int joint = -1;
  ROAM_RETURN_IF_ERROR(AddJoint(skeleton_.joint_names[parent] + "_End", parent, true, &joint));
  ROAM_RETURN_IF_ERROR(ExpectKeyword("{", "after End Site"));
  ROAM_RETURN_IF_ERROR(ExpectKeyword("OFFSET", "in End Site"));
  ROAM_RETURN_IF_ERROR(ReadOffset(joint));
  return ExpectKeyword("}", "closing End Site");
}

// Joints are read with an explicit stack (no recursion), so nesting depth is a checked
// number rather than a stack overflow.
Status BvhParser::ReadHierarchy() {
  ROAM_RETURN_IF_ERROR(ExpectKeyword("HIERARCHY", "at the start"));
  ROAM_RETURN_IF_ERROR(ExpectKeyword("ROOT", "after HIERARCHY"));
  std::vector<int> open_joints(1, -1);
  ROAM_RETURN_IF_ERROR(ReadJointStart(-1, &open_joints.back()));
  std::string_view token;
  while (!open_joints.empty()) {
    const int joint = open_joints.back();
    const std::string& name = skeleton_.joint_names[joint];
    if (!reader_.Next(&token)) return Error("file ends inside joint " + name);
    if (EqualsIgnoreCase(token, "OFFSET")) {
      ROAM_RETURN_IF_ERROR(ReadOffset(joint));
    } else if (EqualsIgnoreCase(token, "CHANNELS")) {
      ROAM_RETURN_IF_ERROR(ReadChannels(joint));
    } else if (EqualsIgnoreCase(token, "JOINT")) {
      if (static_cast<int>(open_joints.size()) >= kBvhMaxDepth) {
        return Error("joints nested deeper than " + std::to_string(kBvhMaxDepth));
      }
      int child = -1;
      ROAM_RETURN_IF_ERROR(ReadJointStart(joint, &child));
      open_joints.push_back(child);
    } else if (EqualsIgnoreCase(token, "End")) {
      ROAM_RETURN_IF_ERROR(ReadEndSite(joint));
    } else if (token == "}") {
      if (!has_offset_[joint]) return Error("joint " + name + " has no OFFSET");
      open_joints.pop_back();
    } else {
      return Error("unexpected '" + std::string(token) + "' in joint " + name);
    }
  }
  return Status::Ok();
}

// "Frames: N" and "Frame Time: T"; the colon may also stand alone.
Status BvhParser::ReadMotionHeader(int64_t* frames, float* fps) {
  std::string_view token;
  if (!reader_.Next(&token)) return Error("file ends before MOTION");
  if (EqualsIgnoreCase(token, "ROOT")) {
    return Status::Error(ROAM_ERROR_UNSUPPORTED, "line " + std::to_string(reader_.line()) + ": more than one ROOT");
  }
  if (!EqualsIgnoreCase(token, "MOTION")) return Error("expected MOTION after the hierarchy, found '" + std::string(token) + "'");

  auto read_label = [&](std::string_view word, std::string_view label) -> Status {
    if (!reader_.Next(&token)) return Error("file ends before '" + std::string(label) + "'");
    if (EqualsIgnoreCase(token, label)) return Status::Ok();
    if (EqualsIgnoreCase(token, word) && reader_.NextOnLine(&token) && token == ":") return Status::Ok();
    return Error("expected '" + std::string(label) + "', found '" + std::string(token) + "'");
  };
  ROAM_RETURN_IF_ERROR(read_label("Frames", "Frames:"));
  if (!reader_.NextOnLine(&token) || !io::ParseInt64(token, frames) || *frames < 0) {
    return Error("Frames: needs a non-negative whole number");
  }
  ROAM_RETURN_IF_ERROR(ExpectKeyword("Frame", "after Frames:"));
  if (!reader_.NextOnLine(&token)) return Error("expected 'Frame Time:'");
  if (!EqualsIgnoreCase(token, "Time:") && !(EqualsIgnoreCase(token, "Time") && reader_.NextOnLine(&token) && token == ":")) {
    return Error("expected 'Frame Time:'");
  }
  float frame_time = 0.0f;
  ROAM_RETURN_IF_ERROR(ReadFloatOnLine("Frame Time", &frame_time));
  if (frame_time < 1e-5f || frame_time > 3600.0f) return Error("Frame Time must be a positive number of seconds");
  *fps = 1.0f / frame_time;
  // Snapping needs a whole rate of at least 1: a Frame Time above 100 s (fps < 0.01) would
  // round to 0 fps (found by tests/fuzz/fuzz_bvh).
  if (std::round(*fps) >= 1.0f && std::abs(*fps - std::round(*fps)) < 0.01f) *fps = std::round(*fps);
  return Status::Ok();
}

// False when a scaled position channel overflows to infinity (see ReadOffset).
bool BvhParser::StoreFrame(const std::vector<float>& values, int frame, Clip* clip) const {
  const int joint_count = skeleton_.JointCount();
  for (const JointChannels& channels : channels_) {
    const int joint = channels.joint;
    math::Vec3 position = skeleton_.rest_offsets[joint];
    for (int axis = 0; axis < 3; ++axis) {
      if (channels.position_slot[axis] >= 0) position[axis] = values[channels.position_slot[axis]] * scale_;
    }
    if (!position.allFinite()) return false;
    if (joint == 0) {
      clip->root_translations[frame] = position;
    } else if (animates_joint_translation_) {
      clip->local_translations[static_cast<size_t>(frame) * joint_count + joint] = position;
    }
    math::Vec3 angles = math::Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      if (channels.rotation_slot[i] >= 0) angles[i] = values[channels.rotation_slot[i]] * math::kDegToRad;
    }
    math::Quat rotation = math::QuatFromEuler(angles, channels.order);
    // Per-joint sign continuity over time; the first frame starts with w >= 0.
    const math::Quat reference = frame > 0 ? clip->Rotation(frame - 1, joint) : math::Quat::Identity();
    clip->Rotation(frame, joint) = math::SameHemisphere(rotation, reference);
  }
  return true;
}

Status BvhParser::ReadFrames(int64_t frames, Clip* clip) {
  const int joint_count = skeleton_.JointCount();
  if (frames > 0 && values_per_frame_ == 0) return Error("frames given but the hierarchy declares no CHANNELS");
  // Every value needs at least one character and one separator: check the count against
  // the bytes actually present before allocating anything from it.
  const int64_t min_bytes_per_frame = 2 * static_cast<int64_t>(values_per_frame_);
  if (frames > 0 && frames > (static_cast<int64_t>(reader_.remaining_bytes()) + 1) / min_bytes_per_frame) {
    return Error("Frames: " + std::to_string(frames) + " is more than the rest of the file can hold (truncated?)");
  }
  if (frames * joint_count > io::kMaxClipSamples) {
    return Status::Error(ROAM_ERROR_UNSUPPORTED, "line " + std::to_string(reader_.line()) + ": " + std::to_string(frames) +
                                                     " frames x " + std::to_string(joint_count) + " joints is too large");
  }
  const size_t samples = static_cast<size_t>(frames) * joint_count;
  clip->root_translations.assign(static_cast<size_t>(frames), skeleton_.rest_offsets[0]);
  clip->local_rotations.assign(samples, math::Quat::Identity());
  if (animates_joint_translation_) {
    clip->local_translations.reserve(samples);
    for (int64_t f = 0; f < frames; ++f) {
      clip->local_translations.insert(clip->local_translations.end(), skeleton_.rest_offsets.begin(),
                                      skeleton_.rest_offsets.end());
    }
  }

  std::vector<float> values(values_per_frame_);
  std::string_view token;
  for (int64_t frame = 0; frame < frames; ++frame) {
    const std::string frame_name = "frame " + std::to_string(frame + 1) + " of " + std::to_string(frames);
    if (!reader_.Next(&token)) return Error("file ends before " + frame_name + " (truncated?)");
    for (int v = 0; v < values_per_frame_; ++v) {
      if (v > 0 && !reader_.NextOnLine(&token)) {
        return Error(frame_name + " has " + std::to_string(v) + " values, the hierarchy declares " +
                     std::to_string(values_per_frame_));
      }
      if (!io::ParseFiniteFloat(token, &values[v])) {
        return Error("'" + std::string(token) + "' in " + frame_name + " is not a finite number");
      }
    }
    if (reader_.NextOnLine(&token)) {
      return Error(frame_name + " has more than the " + std::to_string(values_per_frame_) + " values declared");
    }
    if (!StoreFrame(values, static_cast<int>(frame), clip)) {
      return Error("a position in " + frame_name + " overflows at this unit scale");
    }
  }
  if (reader_.Next(&token)) return Error("data after the last of the " + std::to_string(frames) + " frames");
  return Status::Ok();
}

Status BvhParser::Parse(Clip* clip) {
  ROAM_RETURN_IF_ERROR(ReadHierarchy());
  int64_t frames = 0;
  float fps = 0.0f;
  ROAM_RETURN_IF_ERROR(ReadMotionHeader(&frames, &fps));
  clip->skeleton = skeleton_;
  clip->fps = fps;
  return ReadFrames(frames, clip);
}

}  // namespace

Status ImportBvh(std::string_view text, const BvhImportOptions& options, Clip* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportBvh: out is null");
  if (!std::isfinite(options.unit_scale) || options.unit_scale <= 0.0f) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportBvh: unit_scale must be positive");
  }
  return CatchAsStatus("ImportBvh", ROAM_ERROR_PARSE, [&]() -> Status {
    Clip clip;
    BvhParser parser(text, options.unit_scale);
    ROAM_RETURN_IF_ERROR(parser.Parse(&clip));
    *out = std::move(clip);
    return Status::Ok();
  });
}

Status ImportBvhFile(const std::string& path, const BvhImportOptions& options, Clip* out) {
  std::string text;
  ROAM_RETURN_IF_ERROR(io::ReadWholeFile(path, &text));
  return io::WithPath(ImportBvh(text, options, out), path);
}

}  // namespace roam
