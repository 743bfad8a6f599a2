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
