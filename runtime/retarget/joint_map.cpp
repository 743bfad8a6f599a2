#include "retarget/joint_map.h"

namespace roam {
namespace {

using Entry = std::optional<SourcePoint>;
Entry J(const char* name) { return SourcePoint{name, "", 0.0f}; }
Entry Lerp(const char* a, const char* b, float t) { return SourcePoint{a, b, t}; }

// Builds a map from the centre line plus a per-side pattern ("%s" = side token).
JointMap Build(const char* name, std::vector<Entry> centre, const char* left, const char* right,
               const std::vector<std::string>& arm, const std::vector<std::string>& leg) {
  JointMap map{name, std::vector<Entry>(kCanonicalJointCount)};
  for (int j = 0; j < static_cast<int>(centre.size()); ++j) map.points[j] = centre[j];
  auto side_entry = [](const std::string& pattern, const char* token) -> Entry {
    if (pattern.empty()) return std::nullopt;
    std::string out = pattern;
    const size_t at = out.find("%s");
    if (at != std::string::npos) out.replace(at, 2, token);
    return SourcePoint{out, "", 0.0f};
  };
  for (int i = 0; i < 5; ++i) {
    map.points[kLeftShoulder + i] = side_entry(arm[i], left);
    map.points[kRightShoulder + i] = side_entry(arm[i], right);
    map.points[kLeftUpLeg + i] = side_entry(leg[i], left);
    map.points[kRightUpLeg + i] = side_entry(leg[i], right);
  }
  return map;
}

// Bandai Namco: 22 joints, "_L"/"_R" suffixes, zero-length End Sites (so no hand, head or
// toe tips: those bones keep their parent's direction).
JointMap BandaiMap() {
  return Build("bandai",
               {J("Hips"), J("Spine"), Lerp("Spine", "Chest", 0.5f), J("Chest"), J("Neck"), J("Head"), std::nullopt},
               "L", "R", {"Shoulder_%s", "UpperArm_%s", "LowerArm_%s", "Hand_%s", ""},
               {"UpperLeg_%s", "LowerLeg_%s", "Foot_%s", "Toes_%s", ""});
}

// CMU (BVH conversion of the ASF skeletons): clavicles branch at Spine1; Neck has a zero
// offset from Spine1, so the canonical neck starts at Neck1. No hand tip: the hand bone has
// zero length and the finger joints hold genuine 180-degree capture glitches (113_15,
// 111_11), so hands keep the forearm's frame.
JointMap CmuMap() {
  return Build("cmu",
               {J("Hips"), J("Spine"), Lerp("Spine", "Spine1", 0.5f), J("Spine1"), J("Neck1"), J("Head"),
                J("Head_End")},
               "Left", "Right", {"%sShoulder", "%sArm", "%sForeArm", "%sHand", ""},
               {"%sUpLeg", "%sLeg", "%sFoot", "%sToeBase", "%sToeBase_End"});
}

// HDM05 ASF: one joint per bone, at the bone's start; clavicles start at lowerneck.
JointMap Hdm05Map() {
  return Build("hdm05",
               {J("root"), J("upperback"), J("thorax"), J("lowerneck"), J("upperneck"), J("head"), J("head_End")},
               "l", "r", {"%sclavicle", "%shumerus", "%sradius", "%swrist", "%sfingers"},
               {"%sfemur", "%stibia", "%sfoot", "%stoes", "%stoes_End"});
}

// The canonical skeleton under its own names: as roam_get_skeleton reports them ("HeadEnd"),
// or as our BVH exports bring them back (End Sites as "<parent>_End").
JointMap CanonicalMap(bool bvh_end_sites) {
  JointMap map{"canonical", std::vector<Entry>(kCanonicalJointCount)};
  const Skeleton& s = CanonicalSkeleton();
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const bool end = bvh_end_sites && s.is_end_site[j];
    map.points[j] = SourcePoint{end ? s.joint_names[s.parents[j]] + "_End" : s.joint_names[j], "", 0.0f};
  }
  return map;
}

bool Covers(const JointMap& map, const Skeleton& source) {
  for (const auto& p : map.points) {
    if (!p) continue;
    if (source.Find(p->a) < 0 || (!p->b.empty() && source.Find(p->b) < 0)) return false;
  }
  return true;
}

}  // namespace

std::optional<JointMap> JointMapForSkeleton(const Skeleton& source) {
  for (JointMap map : {CanonicalMap(true), CanonicalMap(false), BandaiMap(), CmuMap(), Hdm05Map()}) {
    if (Covers(map, source)) return map;
  }
  return std::nullopt;
}

std::vector<ResolvedPoint> ResolveJointMap(const JointMap& map, const Skeleton& source) {
  std::vector<ResolvedPoint> out(map.points.size());
  for (size_t j = 0; j < map.points.size(); ++j) {
    if (!map.points[j]) continue;
    out[j].a = source.Find(map.points[j]->a);
    out[j].b = map.points[j]->b.empty() ? -1 : source.Find(map.points[j]->b);
    out[j].t = map.points[j]->t;
  }
  return out;
}

}  // namespace roam
