#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "math/rotation.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"
#include "test_pose_support.h"

using namespace roam;
using math::Quat;
using math::Vec3;

namespace {

using test::Perturbed;
using test::PoseSample;
using test::Positions;
using test::RandomPose;

// A test energy with a known gradient: E = sum_k w_k . p_k, so dE/dp_k = w_k.
std::vector<Vec3> EnergyWeights() {
  std::vector<Vec3> w;
  for (int k = 0; k < kCanonicalJointCount; ++k) w.emplace_back(std::sin(1.0f + k), std::cos(2.0f * k), 0.5f - 0.03f * k);
  return w;
}

float Energy(const std::vector<Vec3>& pos, const std::vector<Vec3>& w) {
  float e = 0;
  for (size_t k = 0; k < pos.size(); ++k) e += w[k].dot(pos[k]);
  return e;
}

}  // namespace

TEST_CASE("canonical skeleton: rest pose stands on the floor facing +Z with left on +X") {
  const Skeleton& s = CanonicalSkeleton();
  REQUIRE(s.JointCount() == kCanonicalJointCount);
  for (int j = 1; j < s.JointCount(); ++j) CHECK(s.parents[j] < j);
  PoseSample rest;
  rest.root = s.rest_offsets[kHips];
  rest.local.assign(kCanonicalJointCount, Quat::Identity());
  const auto pos = Positions(rest);
  CHECK(pos[kLeftToeBase].y() == doctest::Approx(0.0f).epsilon(1e-6));
  CHECK(pos[kLeftFoot].y() == doctest::Approx(kCanonicalAnkleHeight));
  CHECK(pos[kLeftHand].x() > 0.5f);
  CHECK(pos[kRightHand].x() < -0.5f);
  CHECK(pos[kLeftToeEnd].z() > pos[kLeftFoot].z());
  CHECK(pos[kHeadEnd].y() == doctest::Approx(1.73f).epsilon(1e-3));
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    CHECK(MirrorJoint(MirrorJoint(j)) == j);
    CHECK(pos[MirrorJoint(j)].x() == doctest::Approx(-pos[j].x()));
  }
}

TEST_CASE("FK Validate rejects missing or mis-sized inputs") {
  ForwardKinematicsJob fk;
  CHECK_FALSE(fk.Validate());
  std::vector<Quat> local(kCanonicalJointCount, Quat::Identity()), world(kCanonicalJointCount);
  std::vector<Vec3> pos(kCanonicalJointCount);
  fk.skeleton = &CanonicalSkeleton();
  fk.local_rotations = local;
  fk.world_rotations = world;
  fk.world_positions = pos;
  CHECK(fk.Validate());
  fk.world_positions = std::span<Vec3>(pos).first(3);
  CHECK_FALSE(fk.Run());
}

TEST_CASE("dense position Jacobian matches central finite differences") {
  const PoseSample pose = RandomPose(42);
  std::vector<Quat> world;
  const auto pos = Positions(pose, &world);
  const int n = kCanonicalJointCount;
  std::vector<float> jac(3 * n * (3 + 3 * n));
  PositionJacobianJob job{&CanonicalSkeleton(), world, pos, jac};
  REQUIRE(job.Run());
  Eigen::Map<Eigen::MatrixXf> J(jac.data(), 3 * n, 3 + 3 * n);
  const float h = 1e-3f;
  float worst = 0;
  for (int c = 0; c < 3 + 3 * n; ++c) {
    const auto pp = Positions(Perturbed(pose, c, h)), pm = Positions(Perturbed(pose, c, -h));
    for (int k = 0; k < n; ++k) {
      const Vec3 fd = (pp[k] - pm[k]) / (2 * h);
      worst = std::max(worst, (fd - J.block<3, 1>(3 * k, c)).norm());
    }
  }
  CHECK(worst < 2e-3f);
}

TEST_CASE("pose gradient equals J^T g and matches finite differences of the energy") {
  const PoseSample pose = RandomPose(9);
  std::vector<Quat> world;
  const auto pos = Positions(pose, &world);
  const auto w = EnergyWeights();
  const int n = kCanonicalJointCount;
  std::vector<Vec3> rot_grad(n), scratch(2 * n);
  Vec3 root_grad;
  PoseGradientJob job{&CanonicalSkeleton(), world, pos, w, rot_grad, &root_grad, scratch};
  REQUIRE(job.Run());

  std::vector<float> jac(3 * n * (3 + 3 * n));
  REQUIRE(PositionJacobianJob{&CanonicalSkeleton(), world, pos, jac}.Run());
  Eigen::Map<Eigen::MatrixXf> J(jac.data(), 3 * n, 3 + 3 * n);
  Eigen::VectorXf g(3 * n);
  for (int k = 0; k < n; ++k) g.segment<3>(3 * k) = w[k];
  const Eigen::VectorXf jtg = J.transpose() * g;
  CHECK((jtg.head<3>() - root_grad).norm() < 1e-3f);
  for (int j = 0; j < n; ++j) CHECK((jtg.segment<3>(3 + 3 * j) - rot_grad[j]).norm() < 1e-3f);

  // Rotation-vector parametrisation through the right Jacobian.
  const float h = 1e-3f;
  for (int j : {int(kHips), int(kLeftUpLeg), int(kRightForeArm), int(kSpine2)}) {
    const Vec3 theta = math::RotationVectorFromQuat(pose.local[j]);
    const Vec3 analytic = RotationVectorGradient(theta, rot_grad[j]);
    for (int a = 0; a < 3; ++a) {
      PoseSample plus = pose, minus = pose;
      plus.local[j] = math::QuatFromRotationVector(theta + Vec3::Unit(a) * h);
      minus.local[j] = math::QuatFromRotationVector(theta - Vec3::Unit(a) * h);
      const float fd = (Energy(Positions(plus), w) - Energy(Positions(minus), w)) / (2 * h);
      CHECK(fd == doctest::Approx(analytic[a]).epsilon(0.02).scale(1.0));
    }
  }
}

// Points rigidly attached to joints (p = p_k + R_k o, the goal-pose query points): their
// gradients folded in through attached_moments must match finite differences of
// E = sum_i |p_i - t_i|² over every pose parameter.
TEST_CASE("pose gradient with points attached to joints matches finite differences") {
  const PoseSample pose = RandomPose(17);
  const int n = kCanonicalJointCount;
  struct Attached {
    int joint;
    Vec3 offset, target;
  };
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 0.15f);
  std::vector<Attached> points;
  for (int i = 0; i < 60; ++i) points.push_back({i % n, Vec3(normal(rng), normal(rng), normal(rng)), Vec3(normal(rng), 1.0f + normal(rng), normal(rng))});
  auto world_points = [&](const PoseSample& p) {
    std::vector<Quat> world;
    const auto pos = Positions(p, &world);
    std::vector<Vec3> out;
    for (const auto& a : points) out.push_back(pos[a.joint] + world[a.joint] * a.offset);
    return out;
  };
  auto energy = [&](const PoseSample& p) {
    const auto wp = world_points(p);
    float e = 0;
    for (size_t i = 0; i < wp.size(); ++i) e += (wp[i] - points[i].target).squaredNorm();
    return e;
  };

  std::vector<Quat> world;
  const auto pos = Positions(pose, &world);
  const auto wp = world_points(pose);
  std::vector<Vec3> g(n, Vec3::Zero()), moments(n, Vec3::Zero()), rot_grad(n), scratch(2 * n);
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 gi = 2.0f * (wp[i] - points[i].target);
    g[points[i].joint] += gi;
    moments[points[i].joint] += (wp[i] - pos[points[i].joint]).cross(gi);
  }
  Vec3 root_grad;
  PoseGradientJob job{&CanonicalSkeleton(), world, pos, g, rot_grad, &root_grad, scratch, moments};
  REQUIRE(job.Run());

  const test::GradientComparison fd = test::CompareWithFiniteDifferences(pose, energy, root_grad, rot_grad);
  const float worst = static_cast<float>(fd.worst), largest = static_cast<float>(fd.largest);
  MESSAGE("attached points: worst |FD - analytic| " << worst << " of largest component " << largest);
  CHECK(largest > 1.0f);  // the energy really depends on the pose
  CHECK(worst < 2e-3f * largest);
  // Without the moments the rotation gradients are wrong: the check above can fail.
  const std::vector<Vec3> with_moments = rot_grad;
  PoseGradientJob without{&CanonicalSkeleton(), world, pos, g, rot_grad, &root_grad, scratch};
  REQUIRE(without.Run());
  float change = 0.0f;
  for (int j = 0; j < n; ++j) change = std::max(change, (rot_grad[j] - with_moments[j]).norm());
  CHECK(change > 0.1f * largest);
  // A moments span of the wrong size is refused.
  std::vector<Vec3> short_moments(n - 1);
  CHECK_FALSE(PoseGradientJob{&CanonicalSkeleton(), world, pos, g, rot_grad, &root_grad, scratch, short_moments}.Validate());
}
