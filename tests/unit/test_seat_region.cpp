// The sitting surface found from a cloud (runtime/gps/seat_region.h): on the right layer, with
// the right front, moving rigidly with the cloud, and refusing bad clouds.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "geometry/surface_sampling.h"
#include "gps/seat_region.h"
#include "test_ndf_support.h"

using namespace roam;
using math::Vec3;

namespace {

// A backless stool: a 36 cm round-ish top (an octagonal prism) at 0.62–0.65 m on four legs
// and a footrest ring of thin bars at 0.25 m.
std::vector<Vec3> StoolCloud(uint64_t seed) {
  TriangleMesh mesh;
  test::AppendBox({-0.18f, 0.62f, -0.18f}, {0.18f, 0.65f, 0.18f}, &mesh);
  for (const float x : {-0.16f, 0.13f}) {
    for (const float z : {-0.16f, 0.13f}) test::AppendBox({x, 0.0f, z}, {x + 0.03f, 0.62f, z + 0.03f}, &mesh);
  }
  test::AppendBox({-0.16f, 0.25f, -0.16f}, {0.16f, 0.27f, -0.14f}, &mesh);
  test::AppendBox({-0.16f, 0.25f, 0.14f}, {0.16f, 0.27f, 0.16f}, &mesh);
  PointCloud cloud;
  REQUIRE(SampleSurface(mesh, {1500, seed}, &cloud).ok());
  return cloud.points;
}

}  // namespace

TEST_CASE("seat region: a chair's seat top, in front of its backrest, facing away from it") {
  const std::vector<Vec3> cloud = test::SeatCloud(2000, 3);  // seat top y = 0.47, backrest at z = −0.22…−0.18
  gps::SeatRegion region;
  REQUIRE(gps::BuildSeatRegion(cloud, &region).ok());
  REQUIRE(!region.empty());
  MESSAGE("snap " << region.snap.transpose() << ", deepest " << region.deepest << ", front " << region.front.transpose());
  CHECK(region.snap.y() == doctest::Approx(0.47f).epsilon(0.01));
  CHECK(std::abs(region.snap.x()) < 0.05f);
  CHECK(region.snap.z() > -0.18f);
  CHECK(region.snap.z() < 0.22f);
  // The open seat top is 44 × 40 cm (in front of the backrest): about 20 cm from its edge at
  // the deepest.
  CHECK(region.deepest > 0.12f);
  CHECK(region.deepest < 0.23f);
  REQUIRE(region.has_front);
  CHECK(region.front.dot(Vec3::UnitZ()) > 0.95f);
  CHECK(region.Depth(Vec3(0.0f, 0.5f, 0.05f)) > 0.10f);
  CHECK(region.Depth(Vec3(0.5f, 0.5f, 0.0f)) < -0.2f);  // beside the chair
  CHECK(region.Depth(Vec3(3.0f, 0.5f, 0.0f)) < -2.5f);  // far off the grid, still falling
}

TEST_CASE("seat region: the depth's gradient matches finite differences") {
  const std::vector<Vec3> cloud = test::SeatCloud(2000, 4);
  gps::SeatRegion region;
  REQUIRE(gps::BuildSeatRegion(cloud, &region).ok());
  for (const Vec3& p : {Vec3(0.13f, 0.5f, 0.07f), Vec3(0.27f, 0.5f, 0.01f), Vec3(-0.61f, 0.5f, 0.33f), Vec3(0.03f, 0.5f, 0.19f)}) {
    Vec3 gradient;
    region.Depth(p, &gradient);
    const float h = 1e-3f;
    const float gx = (region.Depth(p + Vec3(h, 0, 0)) - region.Depth(p - Vec3(h, 0, 0))) / (2 * h);
    const float gz = (region.Depth(p + Vec3(0, 0, h)) - region.Depth(p - Vec3(0, 0, h))) / (2 * h);
    INFO("at " << p.transpose() << ": analytic " << gradient.transpose() << ", finite difference " << gx << " " << gz);
    CHECK(std::abs(gradient.x() - gx) < 0.02f);
    CHECK(std::abs(gradient.z() - gz) < 0.02f);
    CHECK(gradient.y() == 0.0f);
  }
}

TEST_CASE("seat region: a stool's top, not its footrest, and no front") {
  const std::vector<Vec3> cloud = StoolCloud(5);
  gps::SeatRegion region;
  REQUIRE(gps::BuildSeatRegion(cloud, &region).ok());
  MESSAGE("snap " << region.snap.transpose() << ", deepest " << region.deepest);
  CHECK(region.snap.y() == doctest::Approx(0.65f).epsilon(0.01));
  CHECK(region.deepest > 0.10f);
  CHECK_FALSE(region.has_front);
}

// The solver's equivariance rests on this: the same cloud turned and shifted gives the same
// surface, turned and shifted.
TEST_CASE("seat region: follows a yawed and shifted cloud") {
  const std::vector<Vec3> cloud = test::SeatCloud(2000, 6);
  gps::SeatRegion region;
  REQUIRE(gps::BuildSeatRegion(cloud, &region).ok());
  for (float turn : {0.4f, 1.3f, 2.9f, 4.4f}) {
    const Eigen::AngleAxisf r(turn, Vec3::UnitY());
    const Vec3 shift(0.7f, 0.2f, -1.1f);
    std::vector<Vec3> moved = cloud;
    for (Vec3& p : moved) p = r * p + shift;
    gps::SeatRegion other;
    REQUIRE(gps::BuildSeatRegion(moved, &other).ok());
    INFO("turn " << turn);
    CHECK(other.points == region.points);
    CHECK((other.snap - (r * region.snap + shift)).norm() < 2e-3f);
    CHECK(other.has_front == region.has_front);
    CHECK((other.front - r * region.front).norm() < 1e-3f);
    CHECK(other.deepest == doctest::Approx(region.deepest).epsilon(0.05));
    for (const Vec3& p : {Vec3(0.1f, 0.5f, 0.0f), Vec3(0.21f, 0.5f, 0.12f), Vec3(-0.4f, 0.5f, 0.3f)}) {
      CHECK(std::abs(other.Depth(r * p + shift) - region.Depth(p)) < 0.01f);
    }
  }
}

TEST_CASE("seat region: too few or non-finite points are refused") {
  std::vector<Vec3> cloud(5, Vec3::Zero());
  gps::SeatRegion region;
  CHECK(gps::BuildSeatRegion(cloud, &region).code == ROAM_ERROR_INVALID_ARGUMENT);
  cloud = test::SeatCloud(500, 1);
  cloud[17].y() = std::numeric_limits<float>::quiet_NaN();
  CHECK(gps::BuildSeatRegion(cloud, &region).code == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(gps::BuildSeatRegion(cloud, nullptr).code == ROAM_ERROR_INVALID_ARGUMENT);
}

