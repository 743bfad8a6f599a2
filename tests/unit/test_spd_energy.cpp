// SPD energy (runtime/gps/spd_energy.h) with a random-weight NDF on a chair cloud: zero at the
// reference pose on the reference object, larger elsewhere, and its analytic gradient agrees
// with finite differences along random directions of all pose parameters.
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "gps/spd_energy.h"
#include "gps/spd_optimizer.h"
#include "math/rotation.h"
#include "test_ndf_support.h"

namespace roam {
namespace {

using math::Vec3;

struct Setup {
  ndf::NdfModel model = test::RandomModel(21);
  ndf::ObjectLatent object;
  std::vector<gps::SpdQuery> queries;
  gps::SpdPose reference_pose;
  std::vector<float> reference;
  Setup() {
    object = test::Encode(model, test::SeatCloud(800, 2));
    gps::SpdQueryOptions options;
    options.samples_per_group = 4;
    REQUIRE(gps::BuildSpdQueries(CanonicalSkeleton(), options, object.norm.scale, &queries).ok());
    std::mt19937 rng(6);
    std::normal_distribution<float> n(0.0f, 0.3f);
    reference_pose.root_translation = Vec3(0.0f, 0.55f, 0.05f);
    for (auto& r : reference_pose.rotations) r = Vec3(n(rng), n(rng), n(rng));
    REQUIRE(gps::ComputeSpdDescriptors(model, object, queries, reference_pose, &reference).ok());
  }
};

gps::SpdPose Step(const gps::SpdPose& pose, const gps::SpdPose& direction, float h) {
  gps::SpdPose out = pose;
  out.root_translation += h * direction.root_translation;
  for (int j = 0; j < kCanonicalJointCount; ++j) out.rotations[j] += h * direction.rotations[j];
  return out;
}

// A direction in pose-parameter space: N(0, 0.1²) per translation and rotation-vector component.
gps::SpdPose RandomDirection(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  gps::SpdPose d;
  d.root_translation = Vec3(n(rng), n(rng), n(rng)) * 0.1f;
  for (auto& r : d.rotations) r = Vec3(n(rng), n(rng), n(rng)) * 0.1f;
  return d;
}

float Dot(const gps::SpdPose& a, const gps::SpdPose& b) {
  float d = a.root_translation.dot(b.root_translation);
  for (int j = 0; j < kCanonicalJointCount; ++j) d += a.rotations[j].dot(b.rotations[j]);
  return d;
}

TEST_CASE("SPD energy: zero at the reference, positive away from it, gradient matches finite differences") {
  Setup s;
  gps::SpdEnergy energy;
  REQUIRE(energy.Prepare(&s.model, &s.object, s.queries, s.reference).ok());
  gps::SpdWeights weights;
  weights.group[kLeftLeg] = weights.group[kRightLeg] = 3.0f;  // the paper's knee weight
  gps::SpdTerms at_reference;
  REQUIRE(energy.Evaluate(s.reference_pose, weights, &at_reference, nullptr).ok());
  CHECK(at_reference.descriptor == doctest::Approx(0.0f).scale(1.0f).epsilon(1e-4));

  std::mt19937 rng(11);
  auto random_direction = [&] { return RandomDirection(rng); };
  const gps::SpdPose pose = Step(s.reference_pose, random_direction(), 1.0f);  // ~6 cm and ~6° per joint away
  gps::SpdTerms terms;
  gps::SpdPose gradient;
  REQUIRE(energy.Evaluate(pose, weights, &terms, &gradient).ok());
  CHECK(terms.descriptor > 1.0f);
  const float h = 2e-3f;
  for (int trial = 0; trial < 4; ++trial) {
    const gps::SpdPose d = random_direction();
    gps::SpdTerms plus, minus;
    REQUIRE(energy.Evaluate(Step(pose, d, h), weights, &plus, nullptr).ok());
    REQUIRE(energy.Evaluate(Step(pose, d, -h), weights, &minus, nullptr).ok());
    const float fd = (plus.Total() - minus.Total()) / (2.0f * h);
    const float analytic = Dot(gradient, d);
    MESSAGE("direction " << trial << ": finite difference " << fd << ", analytic " << analytic << " (E_d " << terms.descriptor << ")");
    CHECK(std::abs(fd - analytic) <= 0.01f * std::abs(analytic) + 1e-2f);
  }
}

// The terms beyond E_d (floor, angle limits, canonical-pose prior, body clearance, planted
// feet, footprint, seat support, facing, upright torso), each switched on where it is active, agree with
// finite differences.
TEST_CASE("SPD energy: every regulariser's gradient matches finite differences") {
  Setup s;
  const std::vector<Vec3> cloud = test::SeatCloud(800, 2);
  gps::SpdPriors priors;
  gps::CanonicalJointPositions(s.reference_pose.rotations, priors.canonical_reference);
  for (int j = 0; j < kCanonicalJointCount; ++j) {  // tight limits around the reference: any change violates them
    priors.limits.lower[j] = s.reference_pose.rotations[j] - Vec3::Constant(0.02f);
    priors.limits.upper[j] = s.reference_pose.rotations[j] + Vec3::Constant(0.02f);
  }
  priors.planted_sole_height = {0.0f, 0.02f};
  priors.faces_front = true;
  priors.torso_up_min = 0.999f;  // stricter than any perturbed pose: E_u is on everywhere
  gps::SeatRegion seat;
  REQUIRE(gps::BuildSeatRegion(cloud, &seat).ok());
  REQUIRE(seat.has_front);
  gps::SpdEnergy energy;
  REQUIRE(energy.Prepare(&s.model, &s.object, s.queries, s.reference, &priors, cloud, &seat).ok());
  gps::SpdWeights weights;
  weights.floor = 50.0f;
  weights.floor_height = 0.3f;
  weights.angle_limits = 10.0f;
  weights.pose_prior = 10.0f;
  weights.clearance = 50.0f;
  weights.body_scale = 2.0f;  // a thick body, so many capsules reach the seat's points
  weights.foot_contact = 20.0f;
  weights.footprint = 20.0f;
  weights.support = 200.0f;
  weights.facing = 20.0f;
  weights.upright = 50.0f;

  std::mt19937 rng(5);
  auto random_direction = [&] { return RandomDirection(rng); };
  // On the seat, then beside it, then on it turned to face the backrest.
  for (const Vec3& shift : {Vec3(0.0f, -0.05f, 0.0f), Vec3(1.2f, 0.0f, 0.4f), Vec3(0.0f, -0.02f, 0.0f)}) {
    gps::SpdPose pose = Step(s.reference_pose, random_direction(), 1.0f);
    pose.root_translation += shift;
    const bool turned = shift.y() == -0.02f;
    if (turned) {
      const math::Quat half_turn(Eigen::AngleAxisf(3.14159265f, Vec3::UnitY()));
      pose.rotations[0] = math::RotationVectorFromQuat(half_turn * math::QuatFromRotationVector(pose.rotations[0]));
    }
    gps::SpdTerms terms;
    gps::SpdPose gradient;
    REQUIRE(energy.Evaluate(pose, weights, &terms, &gradient).ok());
    MESSAGE("E_f " << terms.floor << " E_a " << terms.angle << " E_r " << terms.prior << " E_c " << terms.clearance << " E_k "
                   << terms.foot << " E_t " << terms.footprint << " E_s " << terms.support << " E_o " << terms.facing
                   << " E_u " << terms.upright);
    CHECK(terms.floor > 0.0f);
    CHECK(terms.angle > 0.0f);
    CHECK(terms.prior > 0.0f);
    CHECK(terms.foot > 0.0f);
    if (shift.x() == 0.0f) CHECK(terms.clearance > 0.0f);
    else {
      CHECK(terms.footprint > 0.0f);
      CHECK(terms.support > 0.0f);
    }
    if (turned) CHECK(terms.facing > 0.0f);
    CHECK(terms.upright > 0.0f);
    const float h = 1e-3f;
    for (int trial = 0; trial < 4; ++trial) {
      const gps::SpdPose d = random_direction();
      gps::SpdTerms plus, minus;
      REQUIRE(energy.Evaluate(Step(pose, d, h), weights, &plus, nullptr).ok());
      REQUIRE(energy.Evaluate(Step(pose, d, -h), weights, &minus, nullptr).ok());
      const float fd = (plus.Total() - minus.Total()) / (2.0f * h);
      const float analytic = Dot(gradient, d);
      CHECK(std::abs(fd - analytic) <= 0.005f * std::abs(analytic) + 1e-2f);
    }
  }
  // E_a / E_r without priors is refused rather than silently ignored.
  gps::SpdEnergy bare;
  REQUIRE(bare.Prepare(&s.model, &s.object, s.queries, s.reference).ok());
  gps::SpdTerms terms;
  CHECK(bare.Evaluate(s.reference_pose, weights, &terms, nullptr).code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("SPD energy: the floor term pushes joints up, and bad input is refused") {
  Setup s;
  gps::SpdEnergy energy;
  gps::SpdTerms terms;
  CHECK(energy.Evaluate(s.reference_pose, {}, &terms, nullptr).code == ROAM_ERROR_INVALID_ARGUMENT);  // before Prepare
  CHECK(energy.Prepare(&s.model, &s.object, s.queries, std::span<const float>(s.reference).first(10)).code == ROAM_ERROR_INVALID_ARGUMENT);
  REQUIRE(energy.Prepare(&s.model, &s.object, s.queries, s.reference).ok());
  gps::SpdWeights weights;
  weights.floor = 5.0f;
  weights.floor_height = 0.3f;  // above the toes of a pose whose root is at 0.55 m
  gps::SpdPose gradient;
  REQUIRE(energy.Evaluate(s.reference_pose, weights, &terms, &gradient).ok());
  CHECK(terms.floor > 0.0f);
  gps::SpdWeights no_floor = weights;
  no_floor.floor = 0.0f;
  gps::SpdPose gradient_without;
  gps::SpdTerms without;
  REQUIRE(energy.Evaluate(s.reference_pose, no_floor, &without, &gradient_without).ok());
  CHECK(without.floor == 0.0f);
  // Raising the body lowers the floor term: its root-translation gradient points down.
  CHECK(gradient.root_translation.y() < gradient_without.root_translation.y());
  gps::SpdPose bad = s.reference_pose;
  bad.rotations[3].x() = NAN;
  CHECK(energy.Evaluate(bad, weights, &terms, nullptr).code == ROAM_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace roam

namespace roam {
namespace {

// With the reference object as the target, the reference pose is the global minimum
// (E_d = 0); root-only Adam from a pose shifted by 6 cm and turned by 12° must find it again.
TEST_CASE("SPD optimiser: the root stage recovers a rigidly displaced reference pose") {
  Setup s;
  gps::SpdEnergy energy;
  REQUIRE(energy.Prepare(&s.model, &s.object, s.queries, s.reference).ok());
  gps::SpdPose start = s.reference_pose;
  start.root_translation += Vec3(0.04f, -0.02f, 0.04f);
  const math::Quat turn(Eigen::AngleAxisf(0.21f, Vec3::UnitY()));
  start.rotations[0] = math::RotationVectorFromQuat(turn * math::QuatFromRotationVector(start.rotations[0]));
  gps::SpdOptimizerOptions options = gps::PaperSpdSchedule();
  options.stages.resize(1);  // the root stage only
  gps::SpdResult result;
  REQUIRE(gps::OptimizeSpdPose(energy, start, options, &result).ok());
  gps::SpdTerms before;
  REQUIRE(energy.Evaluate(start, options.stages[0].weights, &before, nullptr).ok());
  const float translation_error = (result.pose.root_translation - s.reference_pose.root_translation).norm();
  const float angle_error = math::QuatFromRotationVector(result.pose.rotations[0])
                                .angularDistance(math::QuatFromRotationVector(s.reference_pose.rotations[0]));
  MESSAGE("root stage: energy " << before.Total() << " -> " << result.stage_energy[0] << ", translation error "
                                << translation_error << " m (from 0.06), orientation error " << angle_error << " rad (from 0.21)");
  CHECK(result.iterations == 250);
  CHECK(result.stage_energy[0] < 0.2f * before.Total());
  CHECK(translation_error < 0.02f);
  CHECK(angle_error < 0.05f);
  // Other joints never move in a root-only stage.
  for (int j = 1; j < kCanonicalJointCount; ++j) CHECK((result.pose.rotations[j] - start.rotations[j]).norm() == 0.0f);
}

TEST_CASE("SPD optimiser refuses bad options") {
  Setup s;
  gps::SpdEnergy energy;
  REQUIRE(energy.Prepare(&s.model, &s.object, s.queries, s.reference).ok());
  gps::SpdResult result;
  CHECK(gps::OptimizeSpdPose(energy, s.reference_pose, {}, &result).code == ROAM_ERROR_INVALID_ARGUMENT);
  gps::SpdOptimizerOptions bad = gps::PaperSpdSchedule();
  bad.translation_rate = NAN;
  CHECK(gps::OptimizeSpdPose(energy, s.reference_pose, bad, &result).code == ROAM_ERROR_INVALID_ARGUMENT);
  bad = gps::PaperSpdSchedule();
  bad.stages[1].iterations = -1;
  CHECK(gps::OptimizeSpdPose(energy, s.reference_pose, bad, &result).code == ROAM_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace roam
