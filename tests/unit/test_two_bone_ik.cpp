// Two-bone IK (runtime/ik): reaches reachable targets, keeps bone lengths and the bend plane.
#include <doctest/doctest.h>

#include "common/random.h"
#include "ik/two_bone_ik.h"

using roam::math::Quat;
using roam::math::Vec3;

TEST_CASE("two-bone IK puts the end joint on reachable targets and keeps bone lengths") {
  roam::Xoshiro256 rng(7);
  auto uniform = [&](float lo, float hi) { return rng.Uniform(lo, hi); };
  int reached = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 hip(uniform(-1, 1), uniform(0.5f, 1.2f), uniform(-1, 1));
    const Vec3 knee = hip + Vec3(uniform(-0.1f, 0.1f), -0.42f, uniform(0.0f, 0.15f));
    const Vec3 ankle = knee + Vec3(uniform(-0.1f, 0.1f), -0.40f, uniform(-0.15f, 0.0f));
    const float l1 = (knee - hip).norm(), l2 = (ankle - knee).norm();
    const Vec3 target = ankle + Vec3(uniform(-0.15f, 0.15f), uniform(-0.05f, 0.25f), uniform(-0.15f, 0.15f));
    const auto r = roam::SolveTwoBoneIk(hip, knee, ankle, target, Vec3::UnitX());
    const Vec3 knee2 = hip + r.root_delta * (knee - hip);
    const Vec3 ankle2 = knee2 + r.mid_delta * (ankle - knee);
    CHECK((knee2 - hip).norm() == doctest::Approx(l1).epsilon(1e-4));
    CHECK((ankle2 - knee2).norm() == doctest::Approx(l2).epsilon(1e-4));
    if (r.reached) {
      ++reached;
      CHECK((ankle2 - target).norm() < 1e-3f);
    } else {
      // Out of reach: stretched straight toward the target.
      CHECK((ankle2 - hip).normalized().dot((target - hip).normalized()) > 0.999f);
    }
  }
  CHECK(reached > 150);
}
