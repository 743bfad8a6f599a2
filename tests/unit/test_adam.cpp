// Adam (runtime/gps/adam.h): the first step moves each parameter by its learning rate
// against the gradient's sign (bias correction), and it minimises an ill-scaled quadratic.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "gps/adam.h"

namespace roam {
namespace {

TEST_CASE("Adam: first step is lr against the gradient sign, per parameter") {
  gps::Adam adam;
  adam.Reset(3);
  std::vector<float> p = {1.0f, 2.0f, 3.0f};
  const std::vector<float> g = {0.5f, -40.0f, 0.0f}, lr = {0.1f, 0.01f, 1.0f};
  adam.Step(p, g, lr);
  CHECK(p[0] == doctest::Approx(0.9f).epsilon(1e-5));
  CHECK(p[1] == doctest::Approx(2.01f).epsilon(1e-5));
  CHECK(p[2] == 3.0f);  // zero gradient: no move
  CHECK(adam.steps() == 1);
}

TEST_CASE("Adam minimises a quadratic whose curvatures differ by 10^4") {
  gps::Adam adam;
  adam.Reset(2);
  std::vector<float> p = {3.0f, -2.0f}, g(2);
  const std::vector<float> lr = {0.05f, 0.05f};
  const float a = 100.0f, b = 0.01f;  // E = a x² + b y²
  for (int i = 0; i < 3000; ++i) {
    g[0] = 2 * a * p[0];
    g[1] = 2 * b * p[1];
    adam.Step(p, g, lr);
  }
  CHECK(std::abs(p[0]) < 0.05f);
  CHECK(std::abs(p[1]) < 0.05f);
  adam.Reset(2);  // Reset forgets the moments
  CHECK(adam.steps() == 0);
}

}  // namespace
}  // namespace roam

// Shared second moments make a step turn with the gradient: the solver's x and z translation
// share one, so its steps do not depend on which way the seat faces.
TEST_CASE("Adam: parameters sharing a second moment step along a turned gradient, turned") {
  const float angle = 0.7f, c = std::cos(angle), s = std::sin(angle);
  const std::vector<int> groups = {0, 0};
  const std::vector<float> rates = {0.1f, 0.1f};
  std::vector<float> a = {0.0f, 0.0f}, b = {0.0f, 0.0f};
  roam::gps::Adam plain, turned, unshared;
  plain.Reset(2), turned.Reset(2), unshared.Reset(2);
  plain.ShareSecondMoments(groups), turned.ShareSecondMoments(groups);
  std::vector<float> u = {0.0f, 0.0f};
  for (int step = 0; step < 5; ++step) {
    const float gx = 1.0f + 0.3f * step, gz = 0.2f - 0.1f * step;  // some varying gradient
    const std::vector<float> g = {gx, gz}, gt = {c * gx - s * gz, s * gx + c * gz};
    plain.Step(a, g, rates);
    turned.Step(b, gt, rates);
    unshared.Step(u, gt, rates);
  }
  CHECK(b[0] == doctest::Approx(c * a[0] - s * a[1]).epsilon(1e-5));
  CHECK(b[1] == doctest::Approx(s * a[0] + c * a[1]).epsilon(1e-5));
  // Per-parameter moments (the default) do not have this property.
  CHECK(std::abs(u[0] - b[0]) + std::abs(u[1] - b[1]) > 1e-3f);
}
