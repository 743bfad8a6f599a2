// The evaluator's measures (sdk/eval, sdk/seats): success curves and their areas, the
// capsule body's penetration, the Chamfer distance and pose change in object frames, the
// seat folder loader and the ablated solver settings.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "eval/eval_objects.h"
#include "eval/shape_change.h"
#include "eval/success_curve.h"
#include "gps/body_capsules.h"
#include "math/rotation.h"
#include "seats/goal_metrics.h"
#include "seats/seat_sets.h"
#include "box_mesh.h"
#include "test_paths.h"

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

using test::Box;

// The canonical rest pose standing with its root at `hips`.
gps::SpdPose Standing(const Vec3& hips) {
  gps::SpdPose pose;
  pose.root_translation = hips;
  return pose;
}

TEST_CASE("Success curves count values within each threshold, and their area is 1 only when everything succeeds at 0") {
  const std::vector<float> values = {0.0f, 0.5f, 1.0f, NAN};
  const sdk::SuccessCurve c = sdk::MakeSuccessCurve(values, 1.0f, 2);
  REQUIRE(c.thresholds.size() == 3);
  CHECK(c.fractions[0] == doctest::Approx(0.25));  // only the 0; NaN never succeeds
  CHECK(c.fractions[1] == doctest::Approx(0.5));
  CHECK(c.fractions[2] == doctest::Approx(0.75));
  CHECK(c.area == doctest::Approx(0.5 * (0.25 + 0.5) / 2 + 0.5 * (0.5 + 0.75) / 2));
  const std::vector<float> perfect = {0.0f, 0.0f};
  CHECK(sdk::MakeSuccessCurve(perfect, 0.1f, 10).area == doctest::Approx(1.0));
  CHECK(sdk::MakeSuccessCurve({}, 0.1f, 10).area == 0.0f);
}

TEST_CASE("The capsule body's penetration is 0 clear of the seat and grows with how far the body is pushed into it") {
  // A box under the standing body's hips: the body above it touches nothing; lowered into
  // it, the hips sphere (radius 0.10) reaches in by the overlap.
  const Vec3 hips_rest = gps::SpdPoseJointPositions(Standing(Vec3::Zero()))[kHips];
  const TriangleMesh box = Box(Vec3(-0.3f, 0.0f, -0.6f), Vec3(0.3f, 0.4f, -0.3f));  // behind the body, no overlap
  std::unique_ptr<sdk::GoalPoseJudge> judge;
  REQUIRE(sdk::GoalPoseJudge::Create(box, Vec3::UnitZ(), 0.0f, &judge).ok());
  CHECK(judge->Measure(Standing(Vec3(0.0f, 1.0f, 0.0f) - hips_rest + Vec3(0, 0, 0))).body_penetration == 0.0f);
  // Move the body back so its hips sphere's centre is 4 cm in front of the box's front face
  // (z = -0.3) at box height: 10 cm radius − 4 cm = 6 cm deep (the sphere is the deepest part).
  const Vec3 hips_at(0.0f, 0.3f, -0.26f);
  const float depth = judge->Measure(Standing(hips_at - hips_rest)).body_penetration;
  CHECK(depth >= doctest::Approx(0.06f).epsilon(0.01));
  CHECK(depth < 0.12f);
  // Centre 3 cm inside the box: 10 + 3 cm.
  const float deeper = judge->Measure(Standing(Vec3(0.0f, 0.3f, -0.33f) - hips_rest)).body_penetration;
  CHECK(deeper >= doctest::Approx(0.13f).epsilon(0.01));
  CHECK(deeper > depth);
  // The spheres follow the radii of body_capsules.h: the hips sphere first.
  std::vector<Vec3> centres;
  std::vector<float> radii;
  sdk::BodySpheres(gps::SpdPoseJointPositions(Standing(Vec3::Zero())), &centres, &radii);
  REQUIRE(!radii.empty());
  CHECK(radii[0] == gps::kCanonicalBodyRadius[kHips]);
  CHECK(centres.size() == radii.size());
}

TEST_CASE("Chamfer distance is 0 for the same cloud and the shift for a shifted copy; object frames undo a yaw and a move") {
  std::vector<Vec3> a;
  for (int i = 0; i < 200; ++i) a.emplace_back(0.0005f * (i % 20), 0.001f * (i / 20), 0.002f * std::sin(0.1f * i));  // within 1 cm
  float d = -1.0f;
  REQUIRE(sdk::ChamferDistance(a, a, &d).ok());
  CHECK(d == 0.0f);
  std::vector<Vec3> far = a;
  for (Vec3& p : far) p.y() += 5.0f;  // far beyond the cloud's extent: every nearest neighbour is ~5 m away
  REQUIRE(sdk::ChamferDistance(a, far, &d).ok());
  CHECK(d == doctest::Approx(5.0f).epsilon(0.005));
  CHECK(sdk::ChamferDistance({}, a, &d).code == ROAM_ERROR_INVALID_ARGUMENT);

  // A chair cloud and the same chair turned 70° and moved: the same pose in each object's
  // frame shows no change; moving the pose 10 cm along the object's front does.
  std::vector<sdk::NamedSeat> seats;
  REQUIRE(sdk::ProceduralSeats(1, 910000, "chair", &seats).ok());
  PointCloud cloud;
  REQUIRE(sdk::SampleSeatCloud(seats[0], &cloud).ok());
  const Quat turn(Eigen::AngleAxisf(70.0f * math::kDegToRad, Vec3::UnitY()));
  const Vec3 move(1.5f, 0.0f, -2.0f);
  std::vector<Vec3> moved;
  for (const Vec3& p : cloud.points) moved.push_back(turn * p + move);
  sdk::ObjectFrame frame, moved_frame;
  REQUIRE(sdk::ObjectFrameOf(cloud.points, &frame).ok());
  REQUIRE(sdk::ObjectFrameOf(moved, &moved_frame).ok());
  gps::SpdPose pose = Standing(Vec3(0.0f, 0.5f, 0.1f));
  pose.rotations[kLeftLeg] = Vec3(1.2f, 0.0f, 0.0f);
  gps::SpdPose turned = pose;
  turned.root_translation = turn * pose.root_translation + move;
  turned.rotations[kHips] = Vec3(0.0f, 70.0f * math::kDegToRad, 0.0f);
  // The frame's origin is the centre of an axis-aligned box, which a turn changes, so only the
  // orientation and the root-aligned joints are compared for the turned copy.
  const sdk::PoseChange same = sdk::MeasurePoseChange(pose, frame, pose, frame);
  CHECK(same.root_translation == 0.0f);
  CHECK(same.root_orientation < 1e-3f);
  CHECK(same.joint_position < 1e-6f);
  CHECK(std::abs(math::WrapAngle(moved_frame.yaw - frame.yaw - 70.0f * math::kDegToRad)) < 2.0f * math::kDegToRad);
  const sdk::PoseChange turned_change = sdk::MeasurePoseChange(turned, moved_frame, pose, frame);
  CHECK(turned_change.root_orientation < 2.0f * math::kDegToRad);
  CHECK(turned_change.joint_position < 1e-5f);  // root-aligned joints do not see the object at all
  gps::SpdPose forward = pose;
  forward.rotations[kLeftArm] = Vec3(0.0f, 0.0f, 1.0f);
  CHECK(sdk::MeasurePoseChange(forward, frame, pose, frame).joint_position > 0.01f);
}

TEST_CASE("Seat folders load with their manifest's categories; bad folders and categories are refused") {
  std::vector<sdk::NamedSeat> seats;
  REQUIRE(sdk::LoadSeatFolder(test::SdkDataPath("seats"), &seats).ok());
  REQUIRE(seats.size() == 1);
  CHECK(seats[0].name == "blendswap-cc-0-antiquechair");
  CHECK(seats[0].category == "chair");
  CHECK(seats[0].mesh.TriangleCount() == 9904);
  CHECK(sdk::LoadSeatFolder(test::TestDataPath("no_such_folder"), &seats).code == ROAM_ERROR_IO);
  CHECK(sdk::LoadSeatFolder(test::TestDataPath("motion"), &seats).code == ROAM_ERROR_IO);  // no OBJ there
  CHECK(sdk::ProceduralSeats(2, 5, "throne", &seats).code == ROAM_ERROR_INVALID_ARGUMENT);
  REQUIRE(sdk::ProceduralSeats(2, 5, "sofa3", &seats).ok());
  CHECK(seats[1].name == "sofa3_6");
  CHECK(sdk::ReferenceKind("armchair") == "chair");
  CHECK(sdk::ReferenceKind("l-shaped sofa") == "sofa");
  CHECK(sdk::ReferenceKind("bench") == "stool");
}

TEST_CASE("The ablations change one thing each against the full setting") {
  const std::vector<sdk::Ablation> a = sdk::PaperAblations();
  REQUIRE(a.size() == 10);
  CHECK(a[0].name == "full");
  const gps::GoalOptions full = gps::DefaultGoalOptions();
  CHECK(a[0].options.schedule.stages.size() == full.schedule.stages.size());
  CHECK(a[1].options.schedule.stages.size() == 1);  // joint optimisation
  CHECK_FALSE(a[1].options.schedule.stages[0].root_only);
  int total = 0;
  for (const auto& s : full.schedule.stages) total += s.iterations;
  CHECK(a[1].options.schedule.stages[0].iterations == total);
  for (const auto& s : a[2].options.schedule.stages) CHECK(s.weights.angle_limits == 0.0f);  // no E_a
  CHECK(a[2].options.schedule.stages.back().weights.pose_prior == full.schedule.stages.back().weights.pose_prior);
  for (const auto& s : a[3].options.schedule.stages) CHECK(s.weights.pose_prior == 0.0f);  // no E_r
  CHECK_FALSE(a[5].queries.limb_midpoints);
  CHECK(a[6].queries.centre_jitter > 0.0f);
  CHECK(a[7].options.yaw_starts == 1);
  CHECK(a[9].options.yaw_starts == 4);
}

}  // namespace
}  // namespace roam
