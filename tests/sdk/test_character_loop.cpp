// Closed-loop animation on procedural seats: the shipped l-NSM steps a character from a
// standing start 2-4 m away to the goal pose the goal service found (docs/animation.md).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "control/character_step.h"
#include "control/interaction.h"
#include "geometry/surface_sampling.h"
#include "gps/goal_solver.h"
#include "lnsm/lnsm_model.h"
#include "ndf/ndf_encoder.h"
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
  control::Goal goal;
  goal.active = true;
  goal.action = action;
  std::array<Quat, kCanonicalJointCount> local;
  gps::SpdPoseForwardKinematics(result.pose, local, goal.rotations, goal.positions);
  *cloud_out = cloud.points;
  return goal;
}

struct Run {
  int seated_frame = -1;
  float min_hip_error = 1e9f, final_hip_error = 0.0f;
  float skate_sum = 0.0f;
  int skate_frames = 0;
};

Run Animate(const Models& m, const control::Goal& goal, std::span<const Vec3> cloud, const Vec3& start, float yaw, int frames, bool verbose) {
  control::CharacterState s;
  lnsm::RootFrame root;
  root.position = start;
  root.yaw = yaw;
  control::ResetCharacter(root, &s);
  control::CharacterStepBuffers buffers;
  REQUIRE(buffers.Allocate(m.lnsm, 1).ok());
  control::Interaction in;
  control::BeginInteraction(goal, cloud, {}, s, &in);
  control::CharacterState* list[1] = {&s};
  control::CharacterStepJob job{&m.lnsm, &buffers, list, {}};
  Run r;
  for (int f = 0; f < frames; ++f) {
    const uint32_t events = control::UpdateInteraction(&in, &s);
    if ((events & control::kEventSeated) && r.seated_frame < 0) r.seated_frame = f;
    const auto previous = s.positions;
    REQUIRE(job.Run());
    float skate[2];
    control::FootSkate(s, previous, skate);
    for (int side = 0; side < 2; ++side)
      if (s.contacts[side] > 0.5f) r.skate_sum += skate[side], ++r.skate_frames;
    const float e = (s.positions[kHips] - goal.positions[kHips]).norm();
    r.min_hip_error = std::min(r.min_hip_error, e);
    r.final_hip_error = e;
    if (verbose && f % 10 == 0)
      std::printf("f %3d phase %d root (%.2f %.2f) yaw %.0f hips y %.2f d %.3f w %.2f act %.2f %.2f %.2f %.2f hip err %.3f contacts %.2f %.2f\n", f,
                  static_cast<int>(in.phase), s.root.position.x(), s.root.position.z(), s.root.yaw * math::kRadToDeg, s.positions[kHips].y(),
                  s.goal_distance, s.blend_weight, s.actions[0], s.actions[1], s.actions[2], s.actions[3], e, s.contacts[0], s.contacts[1]);
  }
  return r;
}

}  // namespace

TEST_CASE("character loop: walks to a procedural chair and sits") {
  const Models* m = Shipped();
  if (m == nullptr) return;
  const sdk::GeneratedSeat seat = sdk::GenerateSeat(sdk::SeatCategory::kChair, 3);
  std::vector<Vec3> cloud;
  const control::Goal goal = SolveGoal(*m, seat, lnsm::kSit, &cloud);
  const lnsm::RootFrame goal_root = lnsm::RootFrameFromPose(goal.positions);
  const Vec3 start = goal_root.position + 3.0f * goal_root.Facing();
  const Run r = Animate(*m, goal, cloud, start, goal_root.yaw + math::kPi, 300, false);
  MESSAGE("seated at frame " << r.seated_frame << ", hip error min " << r.min_hip_error << " final " << r.final_hip_error
                              << ", skate " << (r.skate_frames ? r.skate_sum / r.skate_frames : 0.0f) << " m/s");
  CHECK(r.seated_frame >= 0);
  CHECK(r.final_hip_error < 0.05f);
}

}  // namespace roam
