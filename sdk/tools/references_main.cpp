// roam-references: builds the goal-pose reference pairs and the joint-angle limits from the
// motion data and writes them into a model bundle as the "goal_references" model
// (docs/gps.md "Reference pairs" says how each pair is made).
//   roam-references --data ../shared/data --bundle sdk/models/roam_default.roam
//                   [--objects DIR]   (also write each reference seat as OBJ, for the viewer)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "bundle/bundle_io.h"
#include "gps/goal_references.h"
#include "io/gltf_animation_export.h"
#include "io/motion_file.h"
#include "math/rotation.h"
#include "retarget/retarget.h"
#include "seats/seat_generator.h"
#include "seats/surface_cloud.h"
#include "skeleton/forward_kinematics.h"

namespace {

using namespace roam;
using namespace roam::sdk;
namespace fs = std::filesystem;
using math::Quat;
using math::Vec3;

constexpr float kHipClearance = 0.10f;  // pelvis centre above the sitting surface when seated
constexpr int kReferenceCloudPoints = 2000;

bool LoadCanonical(const fs::path& path, const fs::path& asf, Clip* out) {
  MotionFileRequest request;
  request.path = path.string();
  request.asf_path = asf.string();
  Clip source;
  RetargetReport report;
  Status s = ImportMotionFile(request, &source);
  if (s.ok()) s = RetargetToCanonical(source, RetargetOptions{}, out, &report);
  if (!s.ok()) std::fprintf(stderr, "roam-references: %s: %s\n", path.string().c_str(), s.message.c_str());
  return s.ok();
}

std::vector<Vec3> FramePositions(const Clip& clip, int frame) {
  std::vector<Quat> world(kCanonicalJointCount);
  std::vector<Vec3> positions(kCanonicalJointCount);
  ClipFrameForwardKinematics(clip, frame, world, positions);
  return positions;
}

// The seated frame where the body moves least (hips below 0.65 m; mean joint speed over
// ±0.5 s). -1 when the clip never sits.
int SettledSeatedFrame(const Clip& clip) {
  const int n = clip.FrameCount();
  std::vector<std::vector<Vec3>> frames(n);
  for (int f = 0; f < n; ++f) frames[f] = FramePositions(clip, f);
  std::vector<float> speed(n, 0.0f);
  for (int f = 1; f < n; ++f) {
    for (int j = 0; j < kCanonicalJointCount; ++j) speed[f] += (frames[f][j] - frames[f - 1][j]).norm();
    speed[f] *= clip.fps / static_cast<float>(kCanonicalJointCount);
  }
  const int half = static_cast<int>(clip.fps / 2);
  int best = -1;
  float best_score = INFINITY;
  for (int f = half + 1; f + half < n; ++f) {
    bool seated = true;
    float score = 0.0f;
    for (int g = f - half; g <= f + half; ++g) {
      seated = seated && frames[g][kHips].y() < 0.65f;
      score += speed[g];
    }
    if (seated && score < best_score) best_score = score, best = f;
  }
  return best;
}

// The pose of one frame as an SpdPose, turned about +Y by `yaw` around the world origin.
gps::SpdPose PoseOf(const Clip& clip, int frame, float yaw) {
  std::vector<Quat> local(kCanonicalJointCount);
  for (int j = 0; j < kCanonicalJointCount; ++j) local[j] = clip.Rotation(frame, j);
  const Quat turn(Eigen::AngleAxisf(yaw, Vec3::UnitY()));
  local[0] = turn * local[0];
  return gps::SpdPose::FromLocal(turn * clip.root_translations[frame], local);
}

std::vector<Vec3> Positions(const gps::SpdPose& pose) {
  const auto p = gps::SpdPoseJointPositions(pose);
  return {p.begin(), p.end()};
}

// Yaw that turns the pelvis to face +Z (left hip on +X).
float FacingYaw(const std::vector<Vec3>& p) {
  const Vec3 left = p[kLeftUpLeg] - p[kRightUpLeg];
  const Vec3 forward = left.cross(Vec3::UnitY());  // X × Y = Z for a body facing +Z
  return -std::atan2(forward.x(), forward.z());  // undoes forward's angle from +Z about +Y
}

void Translate(gps::SpdPose* pose, const Vec3& by) { pose->root_translation += by; }

float LowestFoot(const std::vector<Vec3>& p) {
  return std::min({p[kLeftToeBase].y(), p[kRightToeBase].y(), p[kLeftFoot].y() - kCanonicalAnkleHeight,
                   p[kRightFoot].y() - kCanonicalAnkleHeight});
}

struct Pair {
  gps::GoalReference reference;
  GeneratedSeat seat;
  uint64_t seed = 0;
  std::string how;
};

// Depth of the deepest joint inside the seat (0 when none is inside), and which joint.
float Penetration(const SeatShape& shape, const std::vector<Vec3>& p, int* joint = nullptr) {
  float worst = 0.0f;
  for (size_t j = 0; j < p.size(); ++j) {
    if (-shape.SignedDistance(p[j]) > worst) {
      worst = -shape.SignedDistance(p[j]);
      if (joint) *joint = static_cast<int>(j);
    }
  }
  return worst;
}

bool Finish(Pair* pair, const char* what) {
  SurfaceCloudOptions options;
  options.min_count = options.max_count = kReferenceCloudPoints;
  options.max_noise_sigma = 0.002f;
  SurfaceCloud cloud;
  if (!SampleSeatSurface(pair->seat.shape, pair->seed, options, &cloud).ok()) return false;
  pair->reference.cloud = cloud.points;
  const std::vector<Vec3> p = Positions(pair->reference.pose);
  int joint = 0;
  const float depth = Penetration(pair->seat.shape, p, &joint);
  std::printf("%-10s %s\n  seat h %.3f w %.2f d %.2f  hips (%.3f %.3f %.3f)  lowest foot %.3f  deepest joint inside %.3f m (%s)\n",
              pair->reference.name.c_str(), what, pair->seat.params.seat_height, pair->seat.params.width, pair->seat.params.depth,
              p[kHips].x(), p[kHips].y(), p[kHips].z(), LowestFoot(p), depth, CanonicalSkeleton().joint_names[joint].c_str());
  return true;
}

// A seated frame on the generated seat of `category` whose height fits it best: the
// pose faces +Z, its lowest foot on the floor, its pelvis kHipClearance above the sitting
// surface and 0.13 m in front of the backrest, on the seat's middle (x = 0).
bool BuildSitPair(const Clip& clip, int frame, SeatCategory category, const char* name, const char* category_word, Pair* out) {
  const float yaw = FacingYaw(FramePositions(clip, frame));
  gps::SpdPose pose = PoseOf(clip, frame, yaw);
  std::vector<Vec3> p = Positions(pose);
  Translate(&pose, Vec3(-p[kHips].x(), -LowestFoot(p), -p[kHips].z()));
  p = Positions(pose);
  const float wanted_seat = p[kHips].y() - kHipClearance;
  float best = INFINITY;
  for (uint64_t seed = 1; seed < 4000; ++seed) {
    GeneratedSeat seat = GenerateSeat(category, seed);
    const SeatParams& s = seat.params;
    const bool backless = std::string_view(category_word) == "stool";
    if ((s.back == BackStyle::kNone) != backless || s.back_slope > 0.2f) continue;
    if (category == SeatCategory::kChair && (s.arms || s.legs == LegStyle::kPanel)) continue;
    // A sofa reaching the floor, so the reference's feet stay in front of it.
    if (category != SeatCategory::kChair && s.legs != LegStyle::kPlinth) continue;
    const float miss = std::abs(s.seat_height - wanted_seat);
    if (miss < best) best = miss, out->seat = std::move(seat), out->seed = seed;
  }
  const SeatParams& s = out->seat.params;
  // Hips 0.13 m in front of the backrest, or further forward until the feet clear the front
  // edge (deep sofas): a body does not put its feet into the seat.
  float rearmost_foot = INFINITY;  // relative to the hips, along z
  for (int j : {kLeftFoot, kRightFoot, kLeftToeBase, kRightToeBase}) rearmost_foot = std::min(rearmost_foot, p[j].z() - p[kHips].z());
  const float hips_z = std::max(s.sit_z - 0.5f * s.depth + 0.13f, s.sit_z + 0.5f * s.depth + 0.04f - rearmost_foot);
  Translate(&pose, Vec3(0.0f, s.seat_height + kHipClearance - p[kHips].y(), hips_z - p[kHips].z()));
  out->reference.name = name;
  out->reference.action = gps::GoalAction::kSit;
  out->reference.category = category_word;
  out->reference.pose = pose;
  char how[256];
  std::snprintf(how, sizeof how, "frame %d (30 fps) turned to face +Z; %s seed %llu; pelvis %.2f m above the seat", frame,
                SeatCategoryName(category), static_cast<unsigned long long>(out->seed), kHipClearance);
  out->how = how;
  return Finish(out, how);
}

// The last frame of a lie-down-on-floor clip, turned so the body runs along x, raised by the
// sofa's seat height (the floor becomes the sitting surface) and centred on a three-seat
// sofa long enough to hold it. Of every candidate clip and both head directions, the one
// whose joints reach least into the sofa wins (arms spread on the floor would otherwise go
// into the backrest).
bool BuildLiePair(std::span<const Clip> clips, std::span<const std::string> clip_names, const char* name, Pair* out) {
  float best_depth = INFINITY;
  for (size_t c = 0; c < clips.size(); ++c) {
    const Clip& clip = clips[c];
    const int frame = clip.FrameCount() - 1;
    for (const float head_side : {-1.0f, 1.0f}) {
      std::vector<Vec3> p = FramePositions(clip, frame);
      const Vec3 body = p[kHead] - p[kHips];
      const float yaw = head_side * 0.5f * static_cast<float>(M_PI) - std::atan2(body.x(), body.z());  // hips->head to head_side·x
      gps::SpdPose pose = PoseOf(clip, frame, yaw);
      p = Positions(pose);
      float lo = INFINITY, hi = -INFINITY, bottom = INFINITY;
      for (const Vec3& q : p) lo = std::min(lo, q.x()), hi = std::max(hi, q.x()), bottom = std::min(bottom, q.y());
      Pair candidate;
      float best = INFINITY;
      for (uint64_t seed = 1; seed < 4000; ++seed) {
        GeneratedSeat seat = GenerateSeat(SeatCategory::kSofa3, seed);
        const SeatParams& s = seat.params;
        if (s.width < hi - lo + 0.1f || s.back == BackStyle::kNone) continue;
        const float score = std::abs(s.seat_height - 0.42f) + (s.arms ? 0.0f : 0.05f);
        if (score < best) best = score, candidate.seat = std::move(seat), candidate.seed = seed;
      }
      if (!std::isfinite(best)) continue;
      const SeatParams& s = candidate.seat.params;
      Translate(&pose, Vec3(-0.5f * (lo + hi), s.seat_height - bottom + 0.01f, s.sit_z - p[kHips].z()));
      const float depth = Penetration(candidate.seat.shape, Positions(pose));
      if (depth >= best_depth) continue;
      best_depth = depth;
      candidate.reference.name = name;
      candidate.reference.action = gps::GoalAction::kLie;
      candidate.reference.category = "sofa";
      candidate.reference.pose = pose;
      char how[256];
      std::snprintf(how, sizeof how, "%s last frame (lying on the floor), head to %sx, raised onto the seat; sofa3 seed %llu",
                    clip_names[c].c_str(), head_side < 0 ? "-" : "+", static_cast<unsigned long long>(candidate.seed));
      candidate.how = how;
      *out = std::move(candidate);
    }
  }
  return std::isfinite(best_depth) && Finish(out, out->how.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, bundle_path, objects;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--data")) data = argv[i + 1];
    else if (!std::strcmp(argv[i], "--bundle")) bundle_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--objects")) objects = argv[i + 1];
  }
  if (data.empty() || bundle_path.empty()) {
    std::fprintf(stderr, "usage: roam-references --data SHARED/data --bundle FILE.roam [--objects DIR]\n");
    return 2;
  }
  const fs::path mocap = fs::path(data) / "mocap";
  std::vector<Clip> clips;
  std::vector<std::string> clip_names;
  auto add = [&](const fs::path& path, const fs::path& asf) {
    Clip clip;
    if (!LoadCanonical(path, asf, &clip)) return false;
    clips.push_back(std::move(clip));
    clip_names.push_back(path.filename().string());
    return true;
  };
  for (const char* name : {"113_15", "111_10", "111_11", "114_04", "77_02"}) {
    if (!add(mocap / "cmu" / (std::string(name) + ".bvh"), {})) return 1;
  }
  std::vector<fs::path> amc, bvh;
  for (const auto& e : fs::directory_iterator(mocap / "hdm05")) {
    if (e.path().extension() == ".amc") amc.push_back(e.path());
  }
  for (const auto& e : fs::directory_iterator(mocap / "bandai")) {
    if (e.path().extension() == ".bvh") bvh.push_back(e.path());
  }
  std::sort(amc.begin(), amc.end());
  std::sort(bvh.begin(), bvh.end());
  for (const fs::path& path : amc) {
    const std::string actor = path.filename().string().substr(0, 6);  // HDM_bd
    if (!add(path, path.parent_path() / (actor + ".asf"))) return 1;
  }
  // Every 10th Bandai clip: all walk and turn styles, enough for the locomotion range.
  for (size_t i = 0; i < bvh.size(); i += 10) {
    if (!add(bvh[i], {})) return 1;
  }

  gps::GoalReferenceSet set;
  std::vector<const Clip*> pointers;
  for (const Clip& c : clips) pointers.push_back(&c);
  if (Status s = gps::ComputeJointLimits(pointers, gps::kJointLimitRelaxRadians, &set.limits); !s.ok()) {
    std::fprintf(stderr, "roam-references: %s\n", s.message.c_str());
    return 1;
  }
  int frames = 0;
  for (const Clip& c : clips) frames += c.FrameCount();
  std::printf("joint limits from %zu clips, %d frames at 30 fps, relaxed by 10 degrees\n", clips.size(), frames);

  std::vector<Pair> pairs(4);
  const int chair_frame = SettledSeatedFrame(clips[0]);  // 113_15: sit in chair and get up
  std::printf("settled seated frame of 113_15: %d\n", chair_frame);
  if (chair_frame < 0) return 1;
  if (!BuildSitPair(clips[0], chair_frame, SeatCategory::kChair, "sit_chair", "chair", &pairs[0])) return 1;
  if (!BuildSitPair(clips[0], chair_frame, SeatCategory::kSofa2, "sit_sofa", "sofa", &pairs[1])) return 1;
  if (!BuildSitPair(clips[0], chair_frame, SeatCategory::kChair, "sit_stool", "stool", &pairs[3])) return 1;
  // The 20 HDM05 clips follow the 5 CMU ones.
  if (!BuildLiePair(std::span<const Clip>(clips).subspan(5, amc.size()), std::span<const std::string>(clip_names).subspan(5, amc.size()),
                    "lie_sofa", &pairs[2])) {
    return 1;
  }

  bundle::ModelBundle bundle;
  if (Status s = bundle::ReadBundleFile(bundle_path, &bundle); !s.ok()) {
    std::fprintf(stderr, "roam-references: %s\n", s.message.c_str());
    return 1;
  }
  for (Pair& pair : pairs) set.references.push_back(pair.reference);
  bundle::ModelData model = gps::GoalReferencesToModel(set, "goal_references_default");
  model.metadata.SetString("limits_source", "CMU 113_15 111_10 111_11 114_04 77_02, HDM05 lieDownFloor 001-020, every 10th Bandai clip; "
                                            "per-component min/max of local rotation vectors, relaxed by 10 degrees");
  model.metadata.SetString("ref0.source", "CMU 113_15 (sit in chair and get up): " + pairs[0].how);
  model.metadata.SetString("ref1.source", "CMU 113_15 (sit in chair and get up): " + pairs[1].how);
  model.metadata.SetString("ref2.source", "HDM05: " + pairs[2].how);
  model.metadata.SetString("ref3.source", "CMU 113_15 (sit in chair and get up), on a chair without a backrest: " + pairs[3].how);
  model.metadata.SetString("licence", "CMU: free for any use incl. products; HDM05: free for research, see docs/data-licences.md; "
                                      "Bandai (limits only): CC BY-NC 4.0");
  std::erase_if(bundle.models, [](const bundle::ModelData& m) { return m.kind == gps::kGoalReferencesKind; });
  bundle.models.push_back(std::move(model));
  if (Status s = bundle::WriteBundleFile(bundle, bundle_path); !s.ok()) {
    std::fprintf(stderr, "roam-references: %s\n", s.message.c_str());
    return 1;
  }
  if (!objects.empty()) {
    fs::create_directories(objects);
    for (const Pair& pair : pairs) {
      const fs::path base = fs::path(objects) / pair.reference.name;
      if (!WriteObj(pair.seat.shape, base.string() + ".obj", pair.how).ok()) return 1;
      const Clip still = gps::SpdPoseClip(pair.reference.pose);  // the pose, the seat beside it
      const TriangleMesh mesh = pair.seat.shape.ToMesh();
      GltfExportOptions options;
      options.scene_mesh = &mesh;
      if (Status s = ExportGltfAnimation(still, options, base.string() + ".gltf"); !s.ok()) {
        std::fprintf(stderr, "roam-references: %s\n", s.message.c_str());
        return 1;
      }
    }
  }
  std::printf("wrote %zu reference pairs into %s\n", pairs.size(), bundle_path.c_str());
  return 0;
}
