// Goal poses from the shipped bundle (NDF + reference pairs) on procedural seats whose exact
// geometry is known (sdk/seats): the hips sit 3–25 cm above the sitting surface, no skeleton
// point is inside the seat, chair sitters keep their feet within 5 cm of the floor and face
// away from the backrest; lying bodies lie on the sofa. Seats are the first ones of fixed
// seed ranges that have a backrest (the shipped pairs are on seats with backrests; a
// backless seat needs a pair of its own, docs/gps.md "Limits").
#include <doctest/doctest.h>

#include <cmath>

#include "geometry/surface_sampling.h"
#include "gps/goal_solver.h"
#include "ndf/ndf_encoder.h"
#include "seats/goal_metrics.h"
#include "seats/seat_generator.h"
#include "test_ndf_support.h"

namespace roam {
namespace {

using math::Vec3;
using sdk::SeatCategory;

struct Shipped {
  ndf::NdfModel model;
  gps::GoalReferenceSet references;
  std::vector<gps::PreparedReference> prepared;

  bool Load() {
    const std::string path = test::ShippedBundleOrSkip();
    if (path.empty()) return false;
    const Status read = gps::ReadGoalBundle(path, &model, &references);
    REQUIRE_MESSAGE(read.ok(), read.message);
    prepared.resize(references.references.size());
    for (size_t i = 0; i < prepared.size(); ++i) {
      REQUIRE(gps::PrepareReference(model, references.references[i], references.limits, {}, &prepared[i]).ok());
    }
    return true;
  }
  const gps::PreparedReference& Get(const char* name) const {
    for (const auto& p : prepared) {
      if (p.source.name == name) return p;
    }
    FAIL("no reference " << name);
    return prepared[0];
  }
};

std::vector<sdk::GeneratedSeat> SeatsWithBacks(SeatCategory category, uint64_t first_seed, int count) {
  std::vector<sdk::GeneratedSeat> seats;
  for (uint64_t seed = first_seed; static_cast<int>(seats.size()) < count; ++seed) {
    sdk::GeneratedSeat seat = sdk::GenerateSeat(category, seed);
    if (seat.params.back != sdk::BackStyle::kNone) seats.push_back(std::move(seat));
  }
  return seats;
}

struct Outcome {
  gps::GoalResult result;
  sdk::GoalPoseMetrics metrics;
  float deepest_inside = 0.0f;  // by the seat's exact signed distance
};

Outcome Solve(const Shipped& shipped, const gps::PreparedReference& reference, const sdk::GeneratedSeat& seat, uint64_t seed) {
  const TriangleMesh mesh = seat.shape.ToMesh();
  PointCloud cloud;
  SurfaceSamplingOptions sampling;
  sampling.count = 2000;
  sampling.seed = seed;
  REQUIRE(SampleSurface(mesh, sampling, &cloud).ok());
  ndf::ObjectLatent latent;
  REQUIRE(ndf::EncodeCloud(shipped.model, cloud.points, &latent).ok());
  gps::SpdEnergy energy;
  Outcome out;
  const Status s = gps::SolveGoalPose(shipped.model, reference, latent, cloud.points, gps::DefaultGoalOptions(), &energy, &out.result);
  REQUIRE_MESSAGE(s.ok(), s.message);
  std::unique_ptr<sdk::GoalPoseJudge> judge;
  REQUIRE(sdk::GoalPoseJudge::Create(mesh, Vec3::UnitZ(), 0.0f, &judge).ok());
  out.metrics = judge->Measure(out.result.pose);
  for (const Vec3& p : sdk::SkeletonCheckPoints(sdk::JointPositions(out.result.pose))) {
    out.deepest_inside = std::max(out.deepest_inside, -seat.shape.SignedDistance(p));
  }
  return out;
}

void CheckSitting(const Outcome& o, bool feet_on_floor) {
  CHECK(o.metrics.hip_clearance >= 0.03f);
  CHECK(o.metrics.hip_clearance <= 0.25f);
  CHECK(o.deepest_inside == 0.0f);
  if (feet_on_floor) CHECK(std::abs(o.metrics.lowest_foot) <= 0.05f);
  CHECK(o.metrics.facing_cos >= 0.7f);  // within 45° of facing away from the backrest
}

TEST_CASE("goal poses: sitting on procedural chairs with backrests") {
  Shipped shipped;
  if (!shipped.Load()) return;
  const auto seats = SeatsWithBacks(SeatCategory::kChair, 910000, 6);
  for (size_t i = 0; i < seats.size(); ++i) {
    const Outcome o = Solve(shipped, shipped.Get("sit_chair"), seats[i], 11 + i);
    INFO("chair " << i << ": hips " << o.metrics.hip_clearance << " m above the seat, deepest point inside " << o.deepest_inside
                  << " m, lowest foot " << o.metrics.lowest_foot << " m, facing cos " << o.metrics.facing_cos);
    CheckSitting(o, true);
  }
}

TEST_CASE("goal poses: sitting on procedural sofas") {
  Shipped shipped;
  if (!shipped.Load()) return;
  const auto seats = SeatsWithBacks(SeatCategory::kSofa3, 920000, 3);
  for (size_t i = 0; i < seats.size(); ++i) {
    const Outcome o = Solve(shipped, shipped.Get("sit_sofa"), seats[i], 21 + i);
    INFO("sofa " << i << ": hips " << o.metrics.hip_clearance << " m above the seat, deepest point inside " << o.deepest_inside
                 << " m, facing cos " << o.metrics.facing_cos);
    CheckSitting(o, false);
  }
}

TEST_CASE("goal poses: lying on procedural sofas") {
  Shipped shipped;
  if (!shipped.Load()) return;
  const auto seats = SeatsWithBacks(SeatCategory::kSofa3, 930000, 3);
  for (size_t i = 0; i < seats.size(); ++i) {
    const Outcome o = Solve(shipped, shipped.Get("lie_sofa"), seats[i], 31 + i);
    const std::vector<Vec3> p = sdk::JointPositions(o.result.pose);
    INFO("sofa " << i << ": hips " << o.metrics.hip_clearance << " m above the seat, deepest point inside " << o.deepest_inside
                 << " m, head height " << p[kHead].y());
    CHECK(o.metrics.hip_clearance >= 0.03f);
    CHECK(o.metrics.hip_clearance <= 0.25f);
    CHECK(o.deepest_inside <= 0.05f);
    // Lying: the body is horizontal, the head no higher than 0.45 m above the hips.
    CHECK(std::abs(p[kHead].y() - p[kHips].y()) <= 0.45f);
  }
}

}  // namespace
}  // namespace roam
