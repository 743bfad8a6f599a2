// Farthest-point sampling (runtime/geometry): the subset the NDF encodes. It must cover the
// cloud evenly, not depend on the cloud's pose, and be far more stable across random scans
// of one object than a random subset of the same size.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <set>

#include "geometry/farthest_point_sampling.h"
#include "test_ndf_support.h"

namespace roam {
namespace {

std::vector<int> Sample(const std::vector<math::Vec3>& cloud, int count) {
  std::vector<int> index(static_cast<size_t>(count), -1);
  std::vector<float> scratch(cloud.size());
  const int written = FarthestPointSample(cloud, count, index, scratch);
  index.resize(static_cast<size_t>(written));
  return index;
}

// Largest distance from any cloud point to its nearest chosen point: the covering radius.
float CoveringRadius(const std::vector<math::Vec3>& cloud, const std::vector<math::Vec3>& chosen) {
  float worst = 0.0f;
  for (const math::Vec3& p : cloud) {
    float nearest = 1e30f;
    for (const math::Vec3& c : chosen) nearest = std::min(nearest, (p - c).squaredNorm());
    worst = std::max(worst, nearest);
  }
  return std::sqrt(worst);
}

std::vector<math::Vec3> Pick(const std::vector<math::Vec3>& cloud, const std::vector<int>& index) {
  std::vector<math::Vec3> out;
  for (const int i : index) out.push_back(cloud[i]);
  return out;
}

TEST_CASE("farthest-point sampling: distinct indices, first the point farthest from the mean") {
  const std::vector<math::Vec3> cloud = test::SeatCloud(1500, 3);
  const std::vector<int> index = Sample(cloud, 256);
  REQUIRE(index.size() == 256);
  CHECK(std::set<int>(index.begin(), index.end()).size() == 256);
  math::Vec3 mean = math::Vec3::Zero();
  for (const auto& p : cloud) mean += p;
  mean /= static_cast<float>(cloud.size());
  for (const auto& p : cloud) CHECK((p - mean).squaredNorm() <= (cloud[index[0]] - mean).squaredNorm());
  // Asking for more than there are gives every point once; bad buffers give nothing.
  CHECK(Sample(cloud, 5000).size() == cloud.size());
  std::vector<int> small(3);
  std::vector<float> scratch(cloud.size());
  CHECK(FarthestPointSample(cloud, 10, small, scratch) == 0);
}

TEST_CASE("farthest-point sampling covers the cloud better than a random subset") {
  const std::vector<math::Vec3> cloud = test::SeatCloud(1500, 4);
  const float fps = CoveringRadius(cloud, Pick(cloud, Sample(cloud, 256)));
  std::mt19937_64 rng(9);
  std::vector<int> random(cloud.size());
  std::iota(random.begin(), random.end(), 0);
  std::shuffle(random.begin(), random.end(), rng);
  random.resize(256);
  const float uniform = CoveringRadius(cloud, Pick(cloud, random));
  MESSAGE("covering radius: farthest-point " << fps << " m, random " << uniform << " m");
  CHECK(fps < 0.6f * uniform);
}

TEST_CASE("farthest-point sampling picks the same points after a rigid motion") {
  const std::vector<math::Vec3> cloud = test::SeatCloud(1200, 5);
  std::mt19937_64 rng(13);
  const math::Mat3 R = test::RandomRotation(rng);
  const math::Vec3 t = test::RandomVector(rng, 3.0f);
  std::vector<math::Vec3> moved;
  for (const auto& p : cloud) moved.push_back(R * p + t);
  const std::vector<int> a = Sample(cloud, 300), b = Sample(moved, 300);
  // Float rounding can swap near-ties late in the sequence; the sets must still agree almost everywhere.
  std::vector<int> sa(a), sb(b);
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  std::vector<int> common;
  std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(common));
  CHECK(common.size() >= 295);
  CHECK(a.front() == b.front());
}

}  // namespace
}  // namespace roam
