// Reference pairs in the bundle (runtime/gps/goal_references.h) and the solver's
// object-tied choices (snap point, principal yaw): round trip, refusals, equivariance.
#include <doctest/doctest.h>

#include <cmath>

#include "gps/goal_references.h"
#include "gps/goal_solver.h"
#include "math/rotation.h"
#include "test_ndf_support.h"
#include "test_pose_support.h"

namespace roam {
namespace {

using math::Vec3;

gps::GoalReferenceSet SampleSet() {
  gps::GoalReferenceSet set;
  for (int j = 1; j < kCanonicalJointCount; ++j) {
    set.limits.lower[j] = Vec3(-0.5f, -0.4f - 0.01f * j, -0.3f);
    set.limits.upper[j] = Vec3(0.6f, 0.5f, 0.4f + 0.01f * j);
  }
  gps::GoalReference ref;
  ref.name = "sit_test";
  ref.action = gps::GoalAction::kLie;
  ref.category = "sofa";
  const test::PoseSample pose = test::RandomPose(3);
  ref.pose = gps::SpdPose::FromLocal(pose.root, pose.local);
  ref.cloud = test::SeatCloud(100, 4);
  set.references.push_back(ref);
  return set;
}

TEST_CASE("goal references: bundle model round trip") {
  const gps::GoalReferenceSet set = SampleSet();
  const bundle::ModelData model = gps::GoalReferencesToModel(set, "refs");
  CHECK(model.kind == gps::kGoalReferencesKind);
  gps::GoalReferenceSet back;
  REQUIRE(gps::LoadGoalReferences(model, &back).ok());
  REQUIRE(back.references.size() == 1);
  const gps::GoalReference& a = set.references[0];
  const gps::GoalReference& b = back.references[0];
  CHECK(b.name == a.name);
  CHECK(b.action == gps::GoalAction::kLie);
  CHECK(b.category == "sofa");
  CHECK((b.pose.root_translation - a.pose.root_translation).norm() == 0.0f);
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    CHECK((b.pose.rotations[j] - a.pose.rotations[j]).norm() == 0.0f);
    CHECK((back.limits.lower[j] - set.limits.lower[j]).norm() == 0.0f);
    CHECK((back.limits.upper[j] - set.limits.upper[j]).norm() == 0.0f);
  }
  REQUIRE(b.cloud.size() == a.cloud.size());
  for (size_t i = 0; i < a.cloud.size(); ++i) CHECK((b.cloud[i] - a.cloud[i]).norm() == 0.0f);
}

TEST_CASE("goal references: malformed models are refused with a parse error") {
  const bundle::ModelData good = gps::GoalReferencesToModel(SampleSet(), "refs");
  gps::GoalReferenceSet out;
  bundle::ModelData m = good;
  m.kind = "ndf";
  CHECK(gps::LoadGoalReferences(m, &out).code == ROAM_ERROR_UNSUPPORTED);
  m = good;
  m.config.SetString("ref0.action", "dance");
  CHECK(gps::LoadGoalReferences(m, &out).code == ROAM_ERROR_PARSE);
  m = good;
  m.config.SetInt("reference_count", 2);  // the second pair's keys are missing
  CHECK(gps::LoadGoalReferences(m, &out).code == ROAM_ERROR_PARSE);
  m = good;
  for (bundle::TensorData& t : m.tensors) {
    if (t.name == "ref0.cloud") t.shape = {10, 3}, t.data.resize(30);  // under 64 points
  }
  CHECK(gps::LoadGoalReferences(m, &out).code == ROAM_ERROR_PARSE);
  m = good;
  std::erase_if(m.tensors, [](const bundle::TensorData& t) { return t.name == "limits.upper"; });
  CHECK(gps::LoadGoalReferences(m, &out).code == ROAM_ERROR_PARSE);
}

// The start of the optimisation must move with the object, or the service is not equivariant.
TEST_CASE("goal solver: snap point and principal yaw follow a yawed and shifted seat") {
  std::vector<Vec3> cloud = test::SeatCloud(1500, 8);
  for (Vec3& p : cloud) p.x() *= 1.6f;  // make the footprint clearly elongated along x
  const Vec3 snap = gps::SeatSnapPoint(cloud);
  const float yaw = gps::PrincipalYaw(cloud);
  // The seat top of SeatCloud is at y = 0.47 and its backrest rises to 0.95.
  CHECK(snap.y() == doctest::Approx(0.47f).epsilon(0.03));
  for (float turn : {0.4f, 1.3f, 2.9f, 4.4f}) {
    const Eigen::AngleAxisf r(turn, Vec3::UnitY());
    const Vec3 shift(0.7f, 0.0f, -1.1f);
    std::vector<Vec3> moved = cloud;
    for (Vec3& p : moved) p = r * p + shift;
    CHECK((gps::SeatSnapPoint(moved) - (r * snap + shift)).norm() < 1e-3f);
    const float expected = std::fmod(yaw + turn, 3.14159265f);
    const float got = gps::PrincipalYaw(moved);
    const float diff = std::abs(std::remainder(got - expected, 3.14159265f));
    CHECK(diff < 1e-3f);
  }
}

TEST_CASE("goal solver: a set cancel flag ends the solve with ROAM_ERROR_CANCELLED") {
  const ndf::NdfModel model = test::RandomModel(9);
  gps::GoalReferenceSet set = SampleSet();
  set.references[0].cloud = test::SeatCloud(400, 5);
  gps::PreparedReference prepared;
  REQUIRE(gps::PrepareReference(model, set.references[0], set.limits, {}, &prepared).ok());
  const ndf::ObjectLatent target = test::Encode(model, set.references[0].cloud);
  std::atomic<bool> cancel{true};
  gps::GoalOptions options = gps::DefaultGoalOptions();
  options.cancel = &cancel;
  gps::SpdEnergy energy;
  gps::GoalResult result;
  CHECK(gps::SolveGoalPose(model, prepared, target, set.references[0].cloud, options, &energy, &result).code == ROAM_ERROR_CANCELLED);
  cancel = false;
  options.yaw_starts = 0;
  CHECK(gps::SolveGoalPose(model, prepared, target, set.references[0].cloud, options, &energy, &result).code == ROAM_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace roam
