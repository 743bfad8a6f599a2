// Closed-loop animation on procedural seats: the shipped l-NSM steps a character from a
// standing start 2-4 m away to the goal pose the goal service found (docs/animation.md).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "animation/approach_run.h"
#include "geometry/surface_sampling.h"
#include "gps/goal_solver.h"
#include "lnsm/lnsm_model.h"
#include "io/motion_file.h"
#include "ndf/ndf_encoder.h"
#include "retarget/host_rig.h"
#include "seats/seat_generator.h"
#include "test_ndf_support.h"

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

struct Models {
  ndf::NdfModel ndf;
  gps::GoalReferenceSet references;
  std::vector<gps::PreparedReference> prepared;
  lnsm::LnsmModel lnsm;
  bool Load() {
    const std::string path = test::ShippedBundleOrSkip();
    if (path.empty()) return false;
    REQUIRE(gps::ReadGoalBundle(path, &ndf, &references).ok());
    prepared.resize(references.references.size());
    for (size_t i = 0; i < prepared.size(); ++i)
      REQUIRE(gps::PrepareReference(ndf, references.references[i], references.limits, {}, &prepared[i]).ok());
    REQUIRE(lnsm::LoadLnsmModelFile(path, &lnsm).ok());
    return true;
  }
};

const Models* Shipped() {
  static Models* models = [] {
    auto* m = new Models;
    if (!m->Load()) {
      delete m;
      return static_cast<Models*>(nullptr);
    }
    return m;
  }();
  return models;
}

control::Goal SolveGoal(const Models& m, const sdk::GeneratedSeat& seat, lnsm::Action action, std::vector<Vec3>* cloud_out) {
  const TriangleMesh mesh = seat.shape.ToMesh();
  PointCloud cloud;
  SurfaceSamplingOptions sampling;
  sampling.count = 2000;
  REQUIRE(SampleSurface(mesh, sampling, &cloud).ok());
  ndf::ObjectLatent latent;
  REQUIRE(ndf::EncodeCloud(m.ndf, cloud.points, &latent).ok());
  std::vector<const gps::PreparedReference*> refs;
  for (const auto& p : m.prepared)
    if ((action == lnsm::kLie) == (p.source.action == gps::GoalAction::kLie)) refs.push_back(&p);
  gps::SpdEnergy energy;
  gps::GoalResult result;
  REQUIRE(gps::SolveGoalPose(m.ndf, refs, latent, cloud.points, gps::DefaultGoalOptions(), &energy, &result).ok());
  *cloud_out = cloud.points;
  return sdk::GoalFromPose(result.pose, action);
}

using Frame = sdk::ApproachFrame;

sdk::ApproachResult Animate(const Models& m, const control::Goal& goal, std::span<const Vec3> cloud, const Vec3& start, float yaw,
                            int frames, bool record) {
  sdk::ApproachOptions options;
  options.start = start;
  options.start_yaw = yaw;
  options.frames = frames;
  options.record = record;
  sdk::ApproachResult r;
  const Status s = sdk::RunApproach(m.lnsm, goal, cloud, options, &r);
  REQUIRE_MESSAGE(s.ok(), s.message);
  return r;
}

// The skating measure of docs/animation.md §4 over a sequence of ankle positions.
// walking_only: only frames without goal blending (before the character settles).
double MeanSkate(const std::vector<Frame>& frames, const std::vector<std::array<Vec3, 2>>& ankles, bool walking_only = false) {
  double sum = 0.0;
  int n = 0;
  for (size_t t = 1; t < frames.size(); ++t)
    for (int side = 0; side < 2; ++side)
      if (frames[t].contacts[side] > 0.5f && (!walking_only || frames[t].blend_weight < 0.01f)) {
        const Vec3 d = ankles[t][side] - ankles[t - 1][side];
        sum += std::hypot(d.x(), d.z()) * lnsm::kFrameRate, ++n;
      }
  return n ? sum / n : 0.0;
}

struct RigCheck {
  float worst_degrees = 0.0f;
  std::string worst_bone;
  int bones = 0, branches = 0;
  double host_skate = 0.0, canonical_skate = 0.0;  // before the goal blending starts
  double host_skate_all = 0.0;                      // every frame, the settling included
  float scale = 1.0f;
  float final_hip_error = 0.0f;  // host hips vs canonical hips at the end
};

// Drives a host rig from a recorded run and measures it against the canonical frames.
RigCheck DriveRig(const Skeleton& skeleton, const sdk::ApproachResult& run) {
  HostRig rig;
  const Status s = HostRig::Create(skeleton, {}, {}, &rig);
  REQUIRE_MESSAGE(s.ok(), s.message);
  RigCheck out;
  out.scale = rig.Scale();
  const int n = rig.JointCount();
  std::vector<Quat> local(n), world(n);
  std::vector<Vec3> pos(n);
  HostRootMotion root;
  int left = -1, right = -1;
  for (int j = 0; j < n; ++j) {
    if (rig.CanonicalOf(j) == kLeftFoot) left = j;
    if (rig.CanonicalOf(j) == kRightFoot) right = j;
  }
  REQUIRE(left >= 0);
  REQUIRE(right >= 0);
  std::vector<std::array<Vec3, 2>> host_ankles, canon_ankles;
  std::vector<float> first_angle;
  for (const Frame& f : run.frames) {
    const Vec3 hips = root.Advance(f.positions[kHips], rig.Scale(), f.blend_weight);
    REQUIRE(rig.Retarget(f.rotations, f.positions, hips, local, world, pos));
    // Every mapped host bone (mapped joint -> mapped descendant) against the canonical bone
    // between the same two joints. The bone a joint's rotation aims (the chain: spine, arms,
    // legs) must match the canonical direction; the other branches (hips -> thighs, chest ->
    // shoulders) are rigid offsets whose rest directions differ between rigs, so they must
    // keep their first-frame angle to the canonical branch (move rigidly with it).
    int bone = 0;
    for (int j = 1; j < n; ++j) {
      const int c = rig.CanonicalOf(j);
      if (c < 0) continue;
      int a = skeleton.parents[j];
      while (a >= 0 && rig.CanonicalOf(a) < 0) a = skeleton.parents[a];
      if (a < 0) continue;
      const Vec3 host = pos[j] - pos[a], canon = f.positions[c] - f.positions[rig.CanonicalOf(a)];
      if (host.norm() < 1e-3f || canon.norm() < 1e-3f) continue;
      float degrees = std::acos(std::clamp(host.normalized().dot(canon.normalized()), -1.0f, 1.0f)) * math::kRadToDeg;
      const bool aimed = rig.AimOf(a) == j;
      if (&f == &run.frames[0]) {
        first_angle.push_back(degrees);
        ++(aimed ? out.bones : out.branches);
      }
      if (!aimed) degrees = std::abs(degrees - first_angle[bone]);
      ++bone;
      if (degrees > out.worst_degrees) out.worst_bone = skeleton.joint_names[a] + "->" + skeleton.joint_names[j];
      out.worst_degrees = std::max(out.worst_degrees, degrees);
    }
    host_ankles.push_back({pos[left], pos[right]});
    canon_ankles.push_back({f.positions[kLeftFoot], f.positions[kRightFoot]});
    out.final_hip_error = (Vec3(hips.x(), 0, hips.z()) - Vec3(f.positions[kHips].x(), 0, f.positions[kHips].z())).norm();
  }
  out.host_skate = MeanSkate(run.frames, host_ankles, true);
  out.canonical_skate = MeanSkate(run.frames, canon_ankles, true);
  out.host_skate_all = MeanSkate(run.frames, host_ankles);
  return out;
}

}  // namespace

// One recorded walk-up-and-sit on procedural chair 3 from 3 m in front, facing it: solved
// and stepped once, read by the tests below.
const sdk::ApproachResult& ChairRun(const Models& m) {
  static const sdk::ApproachResult run = [&] {
    const sdk::GeneratedSeat seat = sdk::GenerateSeat(sdk::SeatCategory::kChair, 3);
    std::vector<Vec3> cloud;
    const control::Goal goal = SolveGoal(m, seat, lnsm::kSit, &cloud);
    const lnsm::RootFrame goal_root = lnsm::RootFrameFromPose(goal.positions);
    return Animate(m, goal, cloud, goal_root.position + 3.0f * goal_root.Facing(), goal_root.yaw + math::kPi, 300, true);
  }();
  return run;
}

TEST_CASE("character loop: walks to a procedural chair and sits") {
  const Models* m = Shipped();
  if (m == nullptr) return;
  const sdk::ApproachResult& r = ChairRun(*m);
  MESSAGE("seated at frame " << r.settled_frame << ", hip PE " << r.hip_pe << " m, final hip error " << r.final_hip_error
                              << " m, skate " << r.MeanSkate() << " m/s");
  CHECK(r.settled_frame >= 0);
  CHECK(r.finite);
  CHECK(r.final_hip_error < 0.05f);
}


TEST_CASE("character loop: Bandai and CMU host rigs keep every mapped bone's direction and their feet planted") {
  const Models* m = Shipped();
  if (m == nullptr) return;
  const sdk::ApproachResult& run = ChairRun(*m);
  // Host rigs in metres: Bandai BVH is in cm, the CMU conversion in units of ~0.0575 m.
  std::vector<std::tuple<std::string, std::string, float>> rigs = {
      {"Bandai", test::SdkDataPath("motion/bandai/dataset-1_walk_normal_001.bvh"), 0.01f},
      {"Bandai at 80 %", test::SdkDataPath("motion/bandai/dataset-1_walk_normal_001.bvh"), 0.008f}};  // a smaller body
  const std::string cmu = std::string(ROAM_SHARED_DATA_DIR) + "/mocap/cmu/113_15.bvh";
  if (std::FILE* f = std::fopen(cmu.c_str(), "rb")) {
    std::fclose(f);
    rigs.push_back({"CMU", cmu, 0.0575f});
  } else {
    MESSAGE("skipping the CMU rig: " << cmu << " not found (shared data absent)");
  }
  for (const auto& [name, path, metres] : rigs) {
    Clip clip;
    MotionFileRequest request;
    request.path = path;
    REQUIRE(ImportMotionFile(request, &clip).ok());
    for (Vec3& offset : clip.skeleton.rest_offsets) offset *= metres;
    const RigCheck r = DriveRig(clip.skeleton, run);
    MESSAGE(name << " rig (" << clip.skeleton.JointCount() << " joints, " << r.bones << " aimed bones + " << r.branches << " branches, leg scale " << r.scale
                 << "): worst bone direction " << r.worst_degrees << " deg (" << r.worst_bone << "); foot skate walking " << 100 * r.host_skate << " cm/s (canonical "
                 << 100 * r.canonical_skate << " cm/s, x scale " << 100 * r.scale * r.canonical_skate << "), all frames " << 100 * r.host_skate_all
                 << " cm/s; hips end " << 100 * r.final_hip_error
                 << " cm from the canonical hips");
    CHECK(r.bones >= 12);
    CHECK(r.worst_degrees <= 5.0f);
    // Feet planted as the canonical ones, at the rig's scale: rotation transfer keeps the
    // directions, and other hip widths and thigh/shin ratios move a planted ankle a little
    // as the pelvis turns (CMU: +12 %). Bounded at +15 %.
    CHECK(r.host_skate <= r.scale * r.canonical_skate * 1.15 + 0.005);
    CHECK(r.final_hip_error < 0.02f);  // seated where the canonical character sits
  }
}

}  // namespace roam

namespace roam {

TEST_CASE("character loop: bidirectional blending brings the hips onto the goal; without it they stay off") {
  const Models* m = Shipped();
  if (m == nullptr) return;
  const sdk::GeneratedSeat seat = sdk::GenerateSeat(sdk::SeatCategory::kChair, 5);
  std::vector<Vec3> cloud;
  const control::Goal goal = SolveGoal(*m, seat, lnsm::kSit, &cloud);
  const lnsm::RootFrame goal_root = lnsm::RootFrameFromPose(goal.positions);
  sdk::ApproachOptions options;
  options.start = goal_root.position + 2.5f * goal_root.Facing();
  options.start_yaw = goal_root.yaw + math::kPi;
  sdk::ApproachResult with, without;
  REQUIRE(sdk::RunApproach(m->lnsm, goal, cloud, options, &with).ok());
  options.bidirectional_blending = false;
  REQUIRE(sdk::RunApproach(m->lnsm, goal, cloud, options, &without).ok());
  MESSAGE("hip / hand / mean joint PE with blending " << 100 * with.hip_pe << " / " << 100 * with.hand_pe << " / " << 100 * with.avg_pe
                                                      << " cm, without " << 100 * without.hip_pe << " / " << 100 * without.hand_pe << " / "
                                                      << 100 * without.avg_pe << " cm");
  CHECK(with.hip_pe < 0.05f);
  CHECK(with.avg_pe < without.avg_pe);
}

TEST_CASE("character loop: lies down on a procedural sofa") {
  const Models* m = Shipped();
  if (m == nullptr) return;
  const sdk::GeneratedSeat seat = sdk::GenerateSeat(sdk::SeatCategory::kSofa3, 7);
  std::vector<Vec3> cloud;
  const control::Goal goal = SolveGoal(*m, seat, lnsm::kLie, &cloud);
  const Vec3 start = Vec3(goal.positions[kHips].x(), 0.0f, goal.positions[kHips].z()) + Vec3(0.0f, 0.0f, 3.0f);
  const sdk::ApproachResult r = Animate(*m, goal, cloud, start, math::kPi, 400, false);
  MESSAGE("lying: approach at frame " << r.approach_frame << ", lying at " << r.settled_frame << ", hip PE " << 100 * r.hip_pe
                                      << " cm, final hip error " << 100 * r.final_hip_error << " cm");
  CHECK(r.finite);
  CHECK(r.settled_frame >= 0);
  CHECK(r.final_hip_error < 0.05f);
}

}  // namespace roam
