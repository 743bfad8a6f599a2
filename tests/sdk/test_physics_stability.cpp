// The ragdoll stability measure (sdk/eval/physics_stability): a supported pose keeps its
// shape for 1 s at 240 Hz, an unsupported one falls; deterministic; bad input refused.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "eval/physics_stability.h"
#include "gps/body_capsules.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"
#include "box_mesh.h"
#include "test_helpers.h"

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

std::vector<Vec3> Pose(const Vec3& root, const std::vector<Quat>& local) {
  std::vector<Quat> world(kCanonicalJointCount);
  std::vector<Vec3> positions(kCanonicalJointCount);
  ForwardKinematicsJob fk;
  fk.skeleton = &CanonicalSkeleton();
  fk.root_translation = root;
  fk.local_rotations = local;
  fk.world_rotations = world;
  fk.world_positions = positions;
  REQUIRE(fk.Run());
  return positions;
}

std::vector<Quat> Rest() { return std::vector<Quat>(kCanonicalJointCount, Quat::Identity()); }

void LowerArms(std::vector<Quat>* local) {
  (*local)[kLeftArm] = test::AxisAngleDeg(-70.0f, Vec3::UnitZ());
  (*local)[kRightArm] = test::AxisAngleDeg(70.0f, Vec3::UnitZ());
}

// Standing, arms lowered, shifted so the soles rest 1 mm above the floor. The ragdoll's soles
// lie on the skeleton's (the toe joints and the heels kCanonicalAnkleHeight below the ankles),
// as goal poses put them on the floor.
std::vector<Vec3> Standing(float lift) {
  std::vector<Quat> local = Rest();
  LowerArms(&local);
  std::vector<Vec3> p = Pose(CanonicalSkeleton().rest_offsets[kHips], local);
  float lowest = std::numeric_limits<float>::infinity();
  for (const Vec3& q : p) lowest = std::min(lowest, q.y());
  for (Vec3& q : p) q.y() += 0.001f - lowest + lift;
  return p;
}

// Seated on a box: thighs horizontal forward, shins vertical, torso upright, arms lowered.
// The hip joints sit 7 cm below the root, and the pelvis capsules (radius 9 cm) reach 16 cm
// below it; the toe joints are 55 cm below the root. Root height = the soles 2 mm above the
// floor; the box top 2 mm below the pelvis capsules.
constexpr float kSeatedRoot = 0.55f + 0.002f;
constexpr float kBoxTop = kSeatedRoot - 0.16f - 0.002f;

std::vector<Vec3> Seated() {
  std::vector<Quat> local = Rest();
  LowerArms(&local);
  for (int up : {kLeftUpLeg, kRightUpLeg}) local[up] = test::AxisAngleDeg(-90.0f, Vec3::UnitX());  // thigh to +Z
  for (int knee : {kLeftLeg, kRightLeg}) local[knee] = test::AxisAngleDeg(90.0f, Vec3::UnitX());   // shin back down
  return Pose(Vec3(0.0f, kSeatedRoot, 0.0f), local);
}

using test::Box;

TriangleMesh SeatBox() { return Box(Vec3(-0.25f, 0.0f, -0.30f), Vec3(0.25f, kBoxTop, 0.20f)); }

sdk::PhysicsResult Simulate(const TriangleMesh& mesh, const std::vector<Vec3>& pose, const sdk::PhysicsOptions& options = {}) {
  sdk::PhysicsResult result;
  const Status s = sdk::SimulateGoalPose(mesh, pose, options, &result);
  REQUIRE_MESSAGE(s.ok(), s.message);
  for (const float d : result.joint_drift) REQUIRE(std::isfinite(d));
  return result;
}

TEST_CASE("physics stability: the box mesh is closed and faces outward") {
  const TriangleMesh box = SeatBox();
  REQUIRE(box.TriangleCount() == 12);
  const Vec3 centre(0.0f, 0.5f * kBoxTop, -0.05f);
  for (int t = 0; t < 12; ++t) {
    const Vec3& a = box.positions[box.indices[3 * t]];
    const Vec3 n = (box.positions[box.indices[3 * t + 1]] - a).cross(box.positions[box.indices[3 * t + 2]] - a);
    CHECK(n.dot(a - centre) > 0.0f);
  }
}

// Measured with Bullet 3.24 at the defaults: standing 1.2 mm (1 mm of it the drop onto the
// floor), lifted 0.31 m, seated 2.1 mm, seated without the box 0.87 m.
TEST_CASE("physics stability: a standing pose on the floor keeps its shape for a second") {
  const sdk::PhysicsResult r = Simulate({}, Standing(0.0f));
  INFO("mean drift " << r.mean_drift << " m, max " << r.max_drift << " m, mass " << r.body_mass << " kg");
  CHECK(r.body_mass > 60.0f);
  CHECK(r.body_mass < 90.0f);
  CHECK(r.mean_drift < 0.01f);
  CHECK(r.max_drift < 0.02f);
}

TEST_CASE("physics stability: the same pose 30 cm in the air falls") {
  const sdk::PhysicsResult r = Simulate({}, Standing(0.30f));
  INFO("mean drift " << r.mean_drift << " m");
  CHECK(r.mean_drift >= 0.2f);
}

TEST_CASE("physics stability: with joints too weak to hold it a standing pose collapses") {
  sdk::PhysicsOptions limp;
  limp.joint_stiffness = 1e-4f;
  limp.joint_damping = 1e-4f;
  const sdk::PhysicsResult r = Simulate({}, Standing(0.0f), limp);
  INFO("mean drift " << r.mean_drift << " m");
  CHECK(r.mean_drift > 0.2f);
}

TEST_CASE("physics stability: a seated pose stays on its box seat and falls without it") {
  const sdk::PhysicsResult on_box = Simulate(SeatBox(), Seated());
  const sdk::PhysicsResult no_box = Simulate({}, Seated());
  INFO("on the box " << on_box.mean_drift << " m, without " << no_box.mean_drift << " m");
  CHECK(on_box.mean_drift < 0.01f);
  CHECK(on_box.max_drift < 0.02f);
  CHECK(no_box.mean_drift > 0.15f);
}

TEST_CASE("physics stability: a degenerate pose (every joint at one point) is simulated, not refused") {
  const std::vector<Vec3> point(kCanonicalJointCount, Vec3(0.0f, 1.0f, 0.0f));
  const sdk::PhysicsResult r = Simulate(SeatBox(), point);
  CHECK(r.body_mass > 0.0f);
  CHECK(r.mean_drift > 0.1f);  // a ball of spheres: it falls onto the box
}

TEST_CASE("physics stability: the same input gives bit-identical drifts") {
  const sdk::PhysicsResult a = Simulate(SeatBox(), Seated());
  const sdk::PhysicsResult b = Simulate(SeatBox(), Seated());
  CHECK(std::memcmp(a.joint_drift.data(), b.joint_drift.data(), sizeof(a.joint_drift)) == 0);
  CHECK(a.body_mass == b.body_mass);
}

TEST_CASE("physics stability: malformed input is refused with INVALID_ARGUMENT") {
  const std::vector<Vec3> good = Standing(0.0f);
  sdk::PhysicsResult r;
  const auto refused = [&](const TriangleMesh& mesh, const std::vector<Vec3>& pose, const sdk::PhysicsOptions& o,
                           sdk::PhysicsResult* out) {
    const Status s = sdk::SimulateGoalPose(mesh, pose, o, out);
    return s.code == ROAM_ERROR_INVALID_ARGUMENT && s.message.rfind("SimulateGoalPose: ", 0) == 0;
  };
  CHECK(refused({}, std::vector<Vec3>(good.begin(), good.end() - 1), {}, &r));
  std::vector<Vec3> nan = good;
  nan[kLeftHand].x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(refused({}, nan, {}, &r));
  sdk::PhysicsOptions zero_rate;
  zero_rate.rate_hz = 0;
  CHECK(refused({}, good, zero_rate, &r));
  sdk::PhysicsOptions bad;
  bad.seconds = std::numeric_limits<float>::infinity();
  CHECK(refused({}, good, bad, &r));
  bad = {};
  bad.density = 0.0f;
  CHECK(refused({}, good, bad, &r));
  bad = {};
  bad.joint_stiffness = -1.0f;
  CHECK(refused({}, good, bad, &r));
  TriangleMesh out_of_range = SeatBox();
  out_of_range.indices[5] = 8;
  CHECK(refused(out_of_range, good, {}, &r));
  TriangleMesh ragged = SeatBox();
  ragged.indices.pop_back();
  CHECK(refused(ragged, good, {}, &r));
  CHECK(refused({}, good, {}, nullptr));
}

}  // namespace
}  // namespace roam
