// SPD query points (runtime/gps/spd_queries.h): the right groups and spread, deterministic,
// attached to the body, and their gradients reach the pose exactly (finite differences).
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gps/spd_queries.h"
#include "math/rotation.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"
#include "test_pose_support.h"

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

using test::PoseSample;

// The tests' poses stand at this root, with rotation vectors of σ = 0.5 rad per component.
PoseSample RandomPose(uint32_t seed) {
  PoseSample p = test::RandomPose(seed, 0.5f);
  p.root = Vec3(0.1f, 0.9f, 0.3f);
  return p;
}

std::vector<Vec3> QueryPositions(const std::vector<gps::SpdQuery>& queries, const PoseSample& p) {
  std::vector<Quat> world;
  const std::vector<Vec3> positions = test::Positions(p, &world);
  std::vector<Vec3> out(queries.size());
  gps::SpdQueryPositions(queries, world, positions, out);
  return out;
}

std::vector<gps::SpdQuery> Build(const gps::SpdQueryOptions& options, float scale) {
  std::vector<gps::SpdQuery> queries;
  const Status s = gps::BuildSpdQueries(CanonicalSkeleton(), options, scale, &queries);
  REQUIRE_MESSAGE(s.ok(), s.message);
  return queries;
}

TEST_CASE("SPD queries: 35 groups, spread sigma x scale, midpoints half-way along the limbs") {
  gps::SpdQueryOptions options;
  options.samples_per_group = 400;
  const float scale = 0.4f;  // metres per NDF unit
  const auto queries = Build(options, scale);
  const int groups = kCanonicalJointCount + gps::kSpdLimbCount;
  REQUIRE(queries.size() == static_cast<size_t>(groups * options.samples_per_group));
  std::vector<Vec3> mean(groups, Vec3::Zero());
  std::vector<int> joint_of(groups, -1);
  for (const auto& q : queries) {
    mean[q.group] += q.offset / static_cast<float>(options.samples_per_group);
    if (joint_of[q.group] < 0) joint_of[q.group] = q.joint;
    CHECK(joint_of[q.group] == q.joint);  // a group hangs from one joint
  }
  double variance = 0;
  for (const auto& q : queries) variance += (q.offset - mean[q.group]).squaredNorm();
  const double sigma = std::sqrt(variance / (3.0 * queries.size()));
  CHECK(sigma == doctest::Approx(options.sigma * scale).epsilon(0.03));
  const float tolerance = 4.0f * options.sigma * scale / std::sqrt(static_cast<float>(options.samples_per_group));
  for (int j = 0; j < kCanonicalJointCount; ++j) CHECK(mean[j].norm() < tolerance);  // centred on the joint
  // Left thigh: hangs from the hip joint, centred half-way to the knee.
  const int thigh = kCanonicalJointCount;
  CHECK(joint_of[thigh] == kLeftUpLeg);
  CHECK((mean[thigh] - 0.5f * CanonicalSkeleton().rest_offsets[kLeftLeg]).norm() < tolerance);
  CHECK(joint_of[kCanonicalJointCount + 7] == kRightForeArm);
}

TEST_CASE("SPD queries: deterministic per seed, and bad input is refused") {
  gps::SpdQueryOptions options;
  const auto a = Build(options, 0.5f), b = Build(options, 0.5f);
  options.seed = 2;
  const auto c = Build(options, 0.5f);
  CHECK(a.size() == 70);  // 35 groups × the default 2 samples
  float same = 0.0f, different = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) {
    same = std::max(same, (a[i].offset - b[i].offset).norm());
    different = std::max(different, (a[i].offset - c[i].offset).norm());
  }
  CHECK(same == 0.0f);
  CHECK(different > 0.01f);
  std::vector<gps::SpdQuery> out;
  CHECK(gps::BuildSpdQueries(CanonicalSkeleton(), options, 0.0f, &out).code == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(gps::BuildSpdQueries(CanonicalSkeleton(), options, NAN, &out).code == ROAM_ERROR_INVALID_ARGUMENT);
  options.samples_per_group = 0;
  CHECK(gps::BuildSpdQueries(CanonicalSkeleton(), options, 0.5f, &out).code == ROAM_ERROR_INVALID_ARGUMENT);
  Skeleton other = CanonicalSkeleton();
  other.AddJoint("Extra", 0, Vec3(0, 0.1f, 0));
  CHECK(gps::BuildSpdQueries(other, {}, 0.5f, &out).code == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(gps::BuildSpdQueries(CanonicalSkeleton(), {}, 0.5f, nullptr).code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("SPD queries: the sampling ablations drop the midpoints or move each group's centre, and nothing else") {
  gps::SpdQueryOptions options;
  const auto bone = Build(options, 0.5f);
  options.limb_midpoints = false;
  const auto joint = Build(options, 0.5f);
  REQUIRE(joint.size() == static_cast<size_t>(kCanonicalJointCount * options.samples_per_group));
  for (size_t i = 0; i < joint.size(); ++i) CHECK((joint[i].offset - bone[i].offset).norm() == 0.0f);  // the same joint samples
  options.limb_midpoints = true;
  options.centre_jitter = 0.05f;
  const auto moved = Build(options, 0.5f);
  REQUIRE(moved.size() == bone.size());
  // Within a group every sample moves by the same offset; groups move differently.
  std::vector<Vec3> shift(kCanonicalJointCount + gps::kSpdLimbCount, Vec3::Constant(NAN));
  float spread = 0.0f, largest = 0.0f;
  for (size_t i = 0; i < moved.size(); ++i) {
    const Vec3 d = moved[i].offset - bone[i].offset;
    Vec3& s = shift[moved[i].group];
    if (!s.allFinite()) s = d;
    spread = std::max(spread, (d - s).norm());
    largest = std::max(largest, d.norm());
  }
  CHECK(spread < 1e-6f);
  CHECK(largest > 0.01f);         // σ 0.05 × 0.5 m = 2.5 cm per axis
  CHECK((shift[0] - shift[1]).norm() > 1e-4f);
  options.centre_jitter = -1.0f;
  std::vector<gps::SpdQuery> out;
  CHECK(gps::BuildSpdQueries(CanonicalSkeleton(), options, 0.5f, &out).code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("SPD queries move rigidly with the body") {
  const auto queries = Build({}, 0.5f);
  const PoseSample pose = RandomPose(4);
  const auto before = QueryPositions(queries, pose);
  // Turn the whole character about +Y by 70° around the world origin, and shift it.
  const Quat turn(Eigen::AngleAxisf(1.2f, Vec3::UnitY()));
  const Vec3 shift(0.4f, 0.0f, -1.1f);
  PoseSample moved = pose;
  moved.root = turn * pose.root + shift;
  moved.local[0] = turn * pose.local[0];
  const auto after = QueryPositions(queries, moved);
  float worst = 0.0f;
  for (size_t i = 0; i < queries.size(); ++i) worst = std::max(worst, (after[i] - (turn * before[i] + shift)).norm());
  CHECK(worst < 1e-5f);
}

TEST_CASE("SPD query gradients reach the pose: fold + PoseGradientJob match finite differences") {
  const auto queries = Build({}, 0.5f);
  const PoseSample pose = RandomPose(8);
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.0f, 0.3f);
  std::vector<Vec3> targets;
  for (size_t i = 0; i < queries.size(); ++i) targets.emplace_back(n(rng), 0.9f + n(rng), n(rng));
  auto energy = [&](const PoseSample& p) {
    const auto q = QueryPositions(queries, p);
    double e = 0;
    for (size_t i = 0; i < q.size(); ++i) e += (q[i] - targets[i]).squaredNorm();
    return e;
  };
  std::vector<Quat> world;
  const std::vector<Vec3> positions = test::Positions(pose, &world);
  const auto q = QueryPositions(queries, pose);
  std::vector<Vec3> dq(q.size());
  for (size_t i = 0; i < q.size(); ++i) dq[i] = 2.0f * (q[i] - targets[i]);
  const int J = kCanonicalJointCount;
  std::vector<Vec3> g(J, Vec3::Zero()), moments(J, Vec3::Zero()), rotation_gradients(J), scratch(2 * J);
  gps::FoldSpdQueryGradients(queries, q, positions, dq, g, moments);
  Vec3 root_gradient;
  REQUIRE(PoseGradientJob{&CanonicalSkeleton(), world, positions, g, rotation_gradients, &root_gradient, scratch, moments}.Run());

  const test::GradientComparison fd = test::CompareWithFiniteDifferences(pose, energy, root_gradient, rotation_gradients);
  const double worst = fd.worst, largest = fd.largest;
  MESSAGE("SPD queries: worst |FD - analytic| " << worst << " of largest gradient component " << largest);
  CHECK(largest > 1.0);
  CHECK(worst < 2e-3 * largest);
}

}  // namespace
}  // namespace roam
