#include "io/asf_amc_import.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <unordered_map>

#include "io/file_io.h"
#include "io/text_reader.h"
#include "math/rotation.h"

namespace roam {
namespace {

using io::EqualsIgnoreCase;
using io::ParseErrorAt;

constexpr float kInchToMetre = 0.0254f;

// How to turn Acclaim rotations (applied in listed order, first listed first) into one of
// our Euler orders, whose first angle is the leftmost factor, i.e. the last one applied.
struct RotationRecipe {
  math::EulerOrder order = math::EulerOrder::kZYX;
  std::array<int, 3> slot{-1, -1, -1};  // value index feeding our i-th angle; -1: angle 0
};

// axes[k]: axis (0..2) of the k-th rotation applied; slots[k]: index of its angle.
RotationRecipe MakeRecipe(const std::vector<int>& axes, const std::vector<int>& slots) {
  RotationRecipe recipe;
  std::string letters;
  for (int k = static_cast<int>(axes.size()) - 1; k >= 0; --k) {
    recipe.slot[letters.size()] = slots[k];
    letters.push_back(static_cast<char>('X' + axes[k]));
  }
  for (char axis : std::string("XYZ")) {  // absent axes rotate by 0: their place is irrelevant
    if (letters.find(axis) == std::string::npos) letters.push_back(axis);
  }
  recipe.order = *math::EulerOrderFromString(letters);  // a permutation by construction
  return recipe;
}

math::Quat ApplyRecipe(const RotationRecipe& recipe, const float* values, float to_radians) {
  math::Vec3 angles = math::Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (recipe.slot[i] >= 0) angles[i] = values[recipe.slot[i]] * to_radians;
  }
  return math::QuatFromEuler(angles, recipe.order);
}

// "XYZ" -> {0, 1, 2}; nullopt-like empty result for anything but a permutation of XYZ.
std::vector<int> AxisOrder(std::string_view letters) {
  if (!math::EulerOrderFromString(letters)) return {};
  std::vector<int> axes;
  for (char c : letters) axes.push_back((c | 0x20) - 'x');
  return axes;
}

bool ParseChannel(std::string_view token, AcclaimChannel* channel) {
  static constexpr std::array<std::pair<std::string_view, AcclaimChannel>, 6> kNames = {{
      {"tx", AcclaimChannel::kTx}, {"ty", AcclaimChannel::kTy}, {"tz", AcclaimChannel::kTz},
      {"rx", AcclaimChannel::kRx}, {"ry", AcclaimChannel::kRy}, {"rz", AcclaimChannel::kRz},
  }};
  for (const auto& [name, value] : kNames) {
    if (EqualsIgnoreCase(token, name)) {
      *channel = value;
      return true;
    }
  }
  return false;
}

bool IsRotation(AcclaimChannel c) { return c >= AcclaimChannel::kRx; }
int ChannelAxis(AcclaimChannel c) { return static_cast<int>(c) % 3; }

// ----------------------------------------------------------------------------- ASF

struct BoneData {
  std::string name;
  math::Vec3 direction = math::Vec3::Zero();
  float length = -1.0f;
  math::Vec3 axis_angles = math::Vec3::Zero();
  std::vector<int> axis_order{0, 1, 2};
  std::vector<AcclaimChannel> channels;
  int line = 0;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, float unit_scale) : reader_(text), unit_scale_(unit_scale) {}
  Status Parse(AsfSkeleton* out);

 private:
  enum class Section { kNone, kSkipped, kUnits, kRoot, kBoneData, kHierarchy };

  Status ReadLine(std::string_view first);
  Status ReadUnits(std::string_view key);
  Status ReadRoot(std::string_view key);
  Status ReadBoneLine(std::string_view key);
  Status ReadHierarchyLine(std::string_view first);
  Status ReadFloats(int count, std::string_view what, float* values);
  Status ReadAxis(std::string_view what, math::Vec3* angles, std::vector<int>* order, bool with_angles);
  Status ReadChannelList(std::vector<AcclaimChannel>* channels, std::string_view what);
  Status Build(AsfSkeleton* out) const;
  Status Error(std::string_view what) const { return ParseErrorAt(reader_.line(), what); }

  io::TextReader reader_;
  float unit_scale_;
  Section section_ = Section::kNone;
  bool seen_bonedata_ = false, seen_hierarchy_ = false;
  bool in_bone_ = false, in_hierarchy_block_ = false, hierarchy_done_ = false;
  float length_unit_ = 1.0f;
  bool degrees_ = true;
  math::Vec3 root_position_ = math::Vec3::Zero();
  math::Vec3 root_orientation_ = math::Vec3::Zero();
  std::vector<int> root_axis_order_{0, 1, 2};
  std::vector<AcclaimChannel> root_channels_;
  std::vector<BoneData> bones_;
  std::unordered_map<std::string, int> bone_index_;
  std::vector<int> parent_;                  // per bone: -1 = root, -2 = not yet placed
  std::vector<std::vector<int>> children_;   // [0] root's, [b + 1] bone b's
};

Status AsfParser::ReadFloats(int count, std::string_view what, float* values) {
  std::string_view token;
  for (int i = 0; i < count; ++i) {
    if (!reader_.NextOnLine(&token)) return Error("missing number in " + std::string(what));
    if (!io::ParseFiniteFloat(token, &values[i])) {
      return Error("'" + std::string(token) + "' in " + std::string(what) + " is not a finite number");
    }
  }
  return Status::Ok();
}

Status AsfParser::ReadAxis(std::string_view what, math::Vec3* angles, std::vector<int>* order, bool with_angles) {
  if (with_angles) ROAM_RETURN_IF_ERROR(ReadFloats(3, what, angles->data()));
  std::string_view token;
  if (!reader_.NextOnLine(&token) || (*order = AxisOrder(token)).empty()) {
    return Error(std::string(what) + " needs an axis order such as XYZ");
  }
  return Status::Ok();
}

Status AsfParser::ReadChannelList(std::vector<AcclaimChannel>* channels, std::string_view what) {
  channels->clear();
  std::string_view token;
  while (reader_.NextOnLine(&token)) {
    AcclaimChannel channel;
    if (!ParseChannel(token, &channel)) {
      if (EqualsIgnoreCase(token, "l")) {
        return Status::Error(ROAM_ERROR_UNSUPPORTED, "line " + std::to_string(reader_.line()) + ": length dof 'l' in " + std::string(what));
      }
      return Error("unknown dof '" + std::string(token) + "' in " + std::string(what));
    }
    for (AcclaimChannel seen : *channels) {
      if (seen == channel) return Error("repeated dof '" + std::string(token) + "' in " + std::string(what));
    }
    channels->push_back(channel);
  }
  return Status::Ok();
}

Status AsfParser::ReadUnits(std::string_view key) {
  std::string_view value;
  if (!reader_.NextOnLine(&value)) return Error(":units " + std::string(key) + " has no value");
  if (EqualsIgnoreCase(key, "length")) {
    if (!io::ParseFiniteFloat(value, &length_unit_) || length_unit_ <= 0.0f) return Error(":units length must be positive");
  } else if (EqualsIgnoreCase(key, "angle")) {
    if (EqualsIgnoreCase(value, "deg")) {
      degrees_ = true;
    } else if (EqualsIgnoreCase(value, "rad")) {
      degrees_ = false;
    } else {
      return Error(":units angle must be deg or rad");
    }
  }
  reader_.SkipLine();  // mass and unknown units do not matter here
  return Status::Ok();
}

Status AsfParser::ReadRoot(std::string_view key) {
  if (EqualsIgnoreCase(key, "order")) {
    ROAM_RETURN_IF_ERROR(ReadChannelList(&root_channels_, ":root order"));
  } else if (EqualsIgnoreCase(key, "axis")) {
    ROAM_RETURN_IF_ERROR(ReadAxis(":root axis", nullptr, &root_axis_order_, false));
  } else if (EqualsIgnoreCase(key, "position")) {
    ROAM_RETURN_IF_ERROR(ReadFloats(3, ":root position", root_position_.data()));
  } else if (EqualsIgnoreCase(key, "orientation")) {
    ROAM_RETURN_IF_ERROR(ReadFloats(3, ":root orientation", root_orientation_.data()));
  } else {
    reader_.SkipLine();
  }
  return Status::Ok();
}

Status AsfParser::ReadBoneLine(std::string_view key) {
  if (!in_bone_) {
    if (!EqualsIgnoreCase(key, "begin")) return Error("expected 'begin' in :bonedata, found '" + std::string(key) + "'");
    if (static_cast<int>(bones_.size()) >= kAsfMaxBones) return Error("more than " + std::to_string(kAsfMaxBones) + " bones");
    in_bone_ = true;
    bones_.emplace_back();
    bones_.back().line = reader_.line();
    return Status::Ok();
  }
  BoneData& bone = bones_.back();
  const std::string where = bone.name.empty() ? std::string("a bone") : "bone " + bone.name;
  std::string_view token;
  if (EqualsIgnoreCase(key, "end")) {
    if (bone.name.empty()) return Error("bone without a name");
    if (bone.length < 0.0f) return Error(where + " has no length");
    const float norm = bone.direction.norm();
    if (norm < 1e-6f && bone.length > 0.0f) return Error(where + " has no direction");
    if (norm >= 1e-6f) bone.direction /= norm;
    if (EqualsIgnoreCase(bone.name, "root") || !bone_index_.emplace(bone.name, static_cast<int>(bones_.size()) - 1).second) {
      return Error("duplicate bone name " + bone.name);
    }
    in_bone_ = false;
  } else if (EqualsIgnoreCase(key, "begin")) {
    return Error("'begin' inside " + where);
  } else if (EqualsIgnoreCase(key, "name")) {
    if (!reader_.NextOnLine(&token)) return Error("bone name missing");
    bone.name = std::string(token);
  } else if (EqualsIgnoreCase(key, "direction")) {
    ROAM_RETURN_IF_ERROR(ReadFloats(3, "the direction of " + where, bone.direction.data()));
  } else if (EqualsIgnoreCase(key, "length")) {
    ROAM_RETURN_IF_ERROR(ReadFloats(1, "the length of " + where, &bone.length));
    if (bone.length < 0.0f) return Error("negative length in " + where);
  } else if (EqualsIgnoreCase(key, "axis")) {
    ROAM_RETURN_IF_ERROR(ReadAxis("the axis of " + where, &bone.axis_angles, &bone.axis_order, true));
  } else if (EqualsIgnoreCase(key, "dof")) {
    ROAM_RETURN_IF_ERROR(ReadChannelList(&bone.channels, "the dof of " + where));
    for (AcclaimChannel channel : bone.channels) {
      if (!IsRotation(channel)) {
        return Status::Error(ROAM_ERROR_UNSUPPORTED, "line " + std::to_string(reader_.line()) + ": translation dof in " + where);
      }
    }
  } else {
    reader_.SkipLine();  // id, limits and their "(lo hi)" continuation lines, bodymass, ...
  }
  return Status::Ok();
}

Status AsfParser::ReadHierarchyLine(std::string_view first) {
  if (!in_hierarchy_block_) {
    if (hierarchy_done_ || !EqualsIgnoreCase(first, "begin")) return Error("expected 'begin' in :hierarchy");
    in_hierarchy_block_ = true;
    return Status::Ok();
  }
  if (EqualsIgnoreCase(first, "end")) {
    in_hierarchy_block_ = false;
    hierarchy_done_ = true;
    return Status::Ok();
  }
  auto lookup = [&](std::string_view name) -> int {  // -1 root, -2 unknown
    if (EqualsIgnoreCase(name, "root")) return -1;
    const auto it = bone_index_.find(std::string(name));
    return it == bone_index_.end() ? -2 : it->second;
  };
  const int parent = lookup(first);
  if (parent == -2) return Error("unknown bone '" + std::string(first) + "' in :hierarchy");
  std::string_view token;
  while (reader_.NextOnLine(&token)) {
    const int child = lookup(token);
    if (child == -2) return Error("unknown bone '" + std::string(token) + "' in :hierarchy");
    if (child == -1) return Error("root cannot be a child in :hierarchy");
    if (parent_[child] != -2) return Error("bone " + std::string(token) + " has two parents");
    parent_[child] = parent;
    children_[parent + 1].push_back(child);
  }
  return Status::Ok();
}

Status AsfParser::ReadLine(std::string_view first) {
  if (first[0] == '#') {
    reader_.SkipLine();
    return Status::Ok();
  }
  if (first[0] == ':') {
    if (in_bone_ || in_hierarchy_block_) return Error("'" + std::string(first) + "' before the open block's 'end' (truncated?)");
    if (EqualsIgnoreCase(first, ":units")) {
      section_ = Section::kUnits;
    } else if (EqualsIgnoreCase(first, ":root")) {
      section_ = Section::kRoot;
    } else if (EqualsIgnoreCase(first, ":bonedata")) {
      if (seen_bonedata_) return Error("second :bonedata");
      section_ = Section::kBoneData;
      seen_bonedata_ = true;
    } else if (EqualsIgnoreCase(first, ":hierarchy")) {
      if (!seen_bonedata_) return Error(":hierarchy before :bonedata");
      if (seen_hierarchy_) return Error("second :hierarchy");
      section_ = Section::kHierarchy;
      seen_hierarchy_ = true;
      parent_.assign(bones_.size(), -2);
      children_.assign(bones_.size() + 1, {});
    } else {
      section_ = Section::kSkipped;  // :version, :name, :documentation, :skin, ...
    }
    reader_.SkipLine();
    return Status::Ok();
  }
  switch (section_) {
    case Section::kNone: return Error("expected an ASF :keyword, found '" + std::string(first) + "'");
    case Section::kSkipped: reader_.SkipLine(); return Status::Ok();
    case Section::kUnits: return ReadUnits(first);
    case Section::kRoot: return ReadRoot(first);
    case Section::kBoneData: return ReadBoneLine(first);
    case Section::kHierarchy: return ReadHierarchyLine(first);
  }
  return Status::Ok();
}

Status AsfParser::Build(AsfSkeleton* out) const {
  const float scale = unit_scale_ > 0.0f ? unit_scale_ : kInchToMetre / length_unit_;
  const float to_radians = degrees_ ? math::kDegToRad : 1.0f;
  out->length_scale = scale;
  out->angles_in_degrees = degrees_;
  Skeleton& skeleton = out->skeleton;
  skeleton.AddJoint("root", -1, root_position_ * scale);

  AsfBone root;
  root.name = "root";
  root.joint = 0;
  root.axis = ApplyRecipe(MakeRecipe(root_axis_order_, root_axis_order_), root_orientation_.data(), to_radians);
  root.channels = root_channels_;
  out->bones.push_back(root);

  // Depth first from the root with an explicit stack; children keep their :hierarchy order.
  std::vector<std::pair<int, int>> pending;  // (bone, parent joint)
  for (auto it = children_[0].rbegin(); it != children_[0].rend(); ++it) pending.emplace_back(*it, 0);
  while (!pending.empty()) {
    const auto [b, parent_joint] = pending.back();
    pending.pop_back();
    const BoneData& bone = bones_[b];
    const int parent_bone = parent_[b];
    const math::Vec3 offset =
        parent_bone < 0 ? math::Vec3::Zero() : math::Vec3(bones_[parent_bone].direction * bones_[parent_bone].length * scale);
    AsfBone asf_bone;
    asf_bone.name = bone.name;
    asf_bone.joint = skeleton.AddJoint(bone.name, parent_joint, offset);
    asf_bone.axis = ApplyRecipe(MakeRecipe(bone.axis_order, bone.axis_order), bone.axis_angles.data(), to_radians);
    asf_bone.channels = bone.channels;
    out->bones.push_back(asf_bone);
    const std::vector<int>& kids = children_[b + 1];
    if (kids.empty()) skeleton.AddJoint(bone.name + "_End", asf_bone.joint, bone.direction * bone.length * scale, true);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) pending.emplace_back(*it, asf_bone.joint);
  }
  for (size_t b = 0; b < bones_.size(); ++b) {
    if (parent_[b] == -2) {
      return ParseErrorAt(bones_[b].line, "bone " + bones_[b].name + " is not connected to root in :hierarchy");
    }
  }
  // Finite lengths times the unit scale can overflow (`:units length 1e-37`, or a large
  // unit_scale): refuse them rather than hand out infinite offsets (shown by tests/fuzz/fuzz_asf).
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    if (!std::isfinite(scale) || !skeleton.rest_offsets[j].allFinite()) {
      return Status::Error(ROAM_ERROR_PARSE, "joint " + skeleton.joint_names[j] + ": lengths overflow at this unit scale");
    }
  }
  return Status::Ok();
}

Status AsfParser::Parse(AsfSkeleton* out) {
  std::string_view first;
  while (reader_.Next(&first)) ROAM_RETURN_IF_ERROR(ReadLine(first));
  if (in_bone_) return Error("file ends inside a bone (truncated?)");
  if (!seen_bonedata_) return Error("no :bonedata section");
  if (!hierarchy_done_) return Error("no complete :hierarchy section (truncated?)");
  return Build(out);
}

// ----------------------------------------------------------------------------- AMC

// Per bone: where its values go, precomputed once.
struct BoneRecipe {
  int joint = -1;
  int value_count = 0;
  RotationRecipe rotation;
  std::array<int, 3> translation_slot{-1, -1, -1};
  math::Quat axis = math::Quat::Identity();
};

BoneRecipe MakeBoneRecipe(const AsfBone& bone) {
  BoneRecipe recipe;
  recipe.joint = bone.joint;
  recipe.axis = bone.axis.normalized();
  recipe.value_count = static_cast<int>(bone.channels.size());
  std::vector<int> axes, slots;
  for (int i = 0; i < recipe.value_count; ++i) {
    const AcclaimChannel channel = bone.channels[i];
    if (IsRotation(channel)) {
      axes.push_back(ChannelAxis(channel));
      slots.push_back(i);
    } else {
      recipe.translation_slot[ChannelAxis(channel)] = i;
    }
  }
  recipe.rotation = MakeRecipe(axes, slots);
  return recipe;
}

class AmcParser {
 public:
  AmcParser(std::string_view text, const AsfSkeleton& asf) : reader_(text), asf_(asf) {}
  Status Parse(Clip* clip);

 private:
  Status Error(std::string_view what) const { return ParseErrorAt(reader_.line(), what); }
  Status FinishFrame(int64_t frame_number, const std::vector<bool>& seen) const;

  io::TextReader reader_;
  const AsfSkeleton& asf_;
};

Status AmcParser::FinishFrame(int64_t frame_number, const std::vector<bool>& seen) const {
  for (size_t b = 0; b < seen.size(); ++b) {
    if (!seen[b] && !asf_.bones[b].channels.empty()) {
      return Error("frame " + std::to_string(frame_number) + " has no line for bone " + asf_.bones[b].name + " (truncated?)");
    }
  }
  return Status::Ok();
}

Status AmcParser::Parse(Clip* clip) {
  const Skeleton& skeleton = asf_.skeleton;
  const int joints = skeleton.JointCount();
  std::vector<BoneRecipe> recipes;
  std::unordered_map<std::string_view, int> by_name;
  for (size_t b = 0; b < asf_.bones.size(); ++b) {
    const AsfBone& bone = asf_.bones[b];
    if (bone.joint < 0 || bone.joint >= joints || bone.channels.size() > 6) {
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAmc: AsfSkeleton is inconsistent");
    }
    recipes.push_back(MakeBoneRecipe(bone));
    by_name.emplace(bone.name, static_cast<int>(b));
  }
  if (recipes.empty() || recipes[0].joint != 0) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAmc: AsfSkeleton has no root");
  float to_radians = asf_.angles_in_degrees ? math::kDegToRad : 1.0f;

  std::vector<bool> seen(recipes.size(), false);
  std::vector<float> values(6);
  int64_t frame_number = -1;  // the number written in the file
  std::string_view token;
  while (reader_.Next(&token)) {
    if (token[0] == '#') {
      reader_.SkipLine();
      continue;
    }
    if (token[0] == ':') {
      if (frame_number >= 0) return Error("header line '" + std::string(token) + "' after the first frame");
      if (EqualsIgnoreCase(token, ":RADIANS")) to_radians = 1.0f;
      if (EqualsIgnoreCase(token, ":DEGREES")) to_radians = math::kDegToRad;
      reader_.SkipLine();  // :FULLY-SPECIFIED and others
      continue;
    }
    int64_t number = 0;
    if (io::ParseInt64(token, &number)) {  // a frame number on its own line starts a frame
      if (reader_.NextOnLine(&token)) return Error("unexpected '" + std::string(token) + "' after frame number");
      if (frame_number >= 0) {
        ROAM_RETURN_IF_ERROR(FinishFrame(frame_number, seen));
        // frame_number + 1 overflows for INT64_MAX (UBSan, found by tests/fuzz/fuzz_amc).
        if (frame_number == std::numeric_limits<int64_t>::max() || number != frame_number + 1) {
          return Error("frame " + std::to_string(number) + " follows frame " + std::to_string(frame_number));
        }
      }
      if (static_cast<int64_t>(clip->FrameCount() + 1) * joints > io::kMaxClipSamples) {
        return Status::Error(ROAM_ERROR_UNSUPPORTED, "line " + std::to_string(reader_.line()) + ": too many frames");
      }
      frame_number = number;
      clip->root_translations.push_back(skeleton.rest_offsets[0]);
      clip->local_rotations.resize(clip->local_rotations.size() + joints, math::Quat::Identity());
      std::fill(seen.begin(), seen.end(), false);
      continue;
    }
    if (frame_number < 0) return Error("expected a frame number, found '" + std::string(token) + "'");
    const auto it = by_name.find(token);
    if (it == by_name.end()) return Error("unknown bone '" + std::string(token) + "'");
    const int b = it->second;
    const BoneRecipe& recipe = recipes[b];
    if (seen[b]) return Error("bone " + std::string(token) + " given twice in frame " + std::to_string(frame_number));
    seen[b] = true;
    for (int i = 0; i < recipe.value_count; ++i) {
      if (!reader_.NextOnLine(&token)) {
        return Error("bone " + asf_.bones[b].name + " needs " + std::to_string(recipe.value_count) + " values, found " + std::to_string(i));
      }
      if (!io::ParseFiniteFloat(token, &values[i])) return Error("'" + std::string(token) + "' is not a finite number");
    }
    if (reader_.NextOnLine(&token)) return Error("bone " + asf_.bones[b].name + " has more than " + std::to_string(recipe.value_count) + " values");

    const int frame = clip->FrameCount() - 1;
    if (b == 0) {
      for (int axis = 0; axis < 3; ++axis) {
        if (recipe.translation_slot[axis] >= 0) clip->root_translations[frame][axis] = values[recipe.translation_slot[axis]] * asf_.length_scale;
      }
      // As for ASF lengths: a finite value times length_scale can overflow (tests/fuzz/fuzz_amc).
      if (!clip->root_translations[frame].allFinite()) return Error("root translation overflows at the skeleton's unit scale");
    }
    // L = C * M * C^-1: the dof rotation M acts in the bone's axis frame C.
    const math::Quat motion = ApplyRecipe(recipe.rotation, values.data(), to_radians);
    const math::Quat local = (recipe.axis * motion * recipe.axis.conjugate()).normalized();
    const math::Quat reference = frame > 0 ? clip->Rotation(frame - 1, recipe.joint) : math::Quat::Identity();
    clip->Rotation(frame, recipe.joint) = math::SameHemisphere(local, reference);
  }
  if (frame_number < 0) return Error("no frames");
  return FinishFrame(frame_number, seen);
}

}  // namespace

Status ImportAsf(std::string_view text, const AsfImportOptions& options, AsfSkeleton* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAsf: out is null");
  if (!std::isfinite(options.unit_scale) || options.unit_scale < 0.0f) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAsf: unit_scale must be 0 (metres) or positive");
  }
  return CatchAsStatus("ImportAsf", ROAM_ERROR_PARSE, [&]() -> Status {
    AsfSkeleton asf;
    AsfParser parser(text, options.unit_scale);
    ROAM_RETURN_IF_ERROR(parser.Parse(&asf));
    *out = std::move(asf);
    return Status::Ok();
  });
}

Status ImportAmc(std::string_view text, const AsfSkeleton& asf, float fps, Clip* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAmc: out is null");
  if (!std::isfinite(fps) || fps <= 0.0f) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ImportAmc: fps must be positive");
  return CatchAsStatus("ImportAmc", ROAM_ERROR_PARSE, [&]() -> Status {
    Clip clip;
    clip.skeleton = asf.skeleton;
    clip.fps = fps;
    AmcParser parser(text, asf);
    ROAM_RETURN_IF_ERROR(parser.Parse(&clip));
    *out = std::move(clip);
    return Status::Ok();
  });
}

Status ImportAsfAmcFiles(const std::string& asf_path, const std::string& amc_path, float fps, Clip* out) {
  std::string text;
  ROAM_RETURN_IF_ERROR(io::ReadWholeFile(asf_path, &text));
  AsfSkeleton asf;
  ROAM_RETURN_IF_ERROR(io::WithPath(ImportAsf(text, {}, &asf), asf_path));
  ROAM_RETURN_IF_ERROR(io::ReadWholeFile(amc_path, &text));
  return io::WithPath(ImportAmc(text, asf, fps, out), amc_path);
}

}  // namespace roam
