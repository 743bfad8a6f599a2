// "0 allocations per call" for the NDF jobs once their workspaces are prepared and warm
// (allocation_counter.h says how allocations are counted).
#include <doctest/doctest.h>

#include "allocation_counter.h"
#include "gps/spd_energy.h"
#include "test_ndf_support.h"

#if ROAM_TEST_COUNT_MALLOC
TEST_CASE("ndf alloc: the counter sees operator new and Eigen's own malloc") {
  CHECK(roam::test::CountAllocations([] { std::vector<int> v(100); }) > 0);
  Eigen::MatrixXf a = Eigen::MatrixXf::Ones(400, 400), b = a, c(400, 400);
  // One product this large makes Eigen allocate its packing buffers (> 128 KiB).
  CHECK(roam::test::CountAllocations([&] { c.noalias() = a * b; }) > 0);
}
#endif

namespace roam {
namespace {

using test::CountAllocations;

// With the default sizes Eigen's own blocking happens to stay under its stack limit on this
// machine (nc = 256 for depth 128: exactly 128 KiB); the paper's 256-wide decoder would not
// (256 × 256 packed floats), which is what ndf::internal::Product's splitting is for.
void CheckNoAllocations(const ndf::NdfConfig& config) {
  const ndf::NdfModel model = test::RandomModel(3, test::kTestWeightScale, config);
  const std::vector<math::Vec3> cloud = test::SeatCloud(900, 1);
  const int D = model.config.DescriptorDim();
  ndf::NdfEncodeWorkspace encode_ws;
  REQUIRE(encode_ws.Prepare(model.config, 1000).ok());
  ndf::ObjectLatent latent;
  ndf::NdfEncodeJob encode;
  encode.model = &model;
  encode.cloud = cloud;
  encode.workspace = &encode_ws;
  encode.latent = &latent;
  REQUIRE(encode.Run().ok());  // warm-up sizes the latent

  const int capacity = 512;
  std::mt19937_64 rng(1);
  const std::vector<math::Vec3> queries = test::QueriesAround(cloud, capacity, rng);
  ndf::NdfQueryWorkspace ws;
  REQUIRE(ws.Prepare(model.config, capacity).ok());
  std::vector<float> logits(capacity), descriptors(capacity * D), reference(capacity * D, 0.01f), weights(capacity, 1.0f);
  std::vector<math::Vec3> gradient(capacity);
  float loss = 0.0f;
  ndf::NdfEvaluateJob evaluate;
  evaluate.model = &model;
  evaluate.latent = &latent;
  evaluate.workspace = &ws;
  ndf::NdfDescriptorGradientJob grad;
  grad.model = &model;
  grad.latent = &latent;
  grad.workspace = &ws;
  grad.loss = &loss;

  auto run_all = [&](size_t count, bool* ok) {
    evaluate.queries = std::span(queries).first(count);
    evaluate.logits = std::span(logits).first(count);
    evaluate.descriptors = std::span(descriptors).first(count * D);
    grad.queries = evaluate.queries;
    grad.reference = std::span<const float>(reference).first(count * D);
    grad.query_weights = std::span<const float>(weights).first(count);
    grad.gradient = std::span(gradient).first(count);
    grad.descriptors = evaluate.descriptors;
    *ok = evaluate.Run().ok() && grad.Run().ok();
  };
  bool ok = false;
  run_all(capacity, &ok);  // warm-up: Eigen's cache-size query and other first-call statics
  REQUIRE(ok);
  for (const size_t count : {size_t(capacity), size_t(1), size_t(200), size_t(129)}) {
    CAPTURE(count);
    const long allocations = CountAllocations([&] { run_all(count, &ok); });
    REQUIRE(ok);
#if ROAM_TEST_COUNT_MALLOC
    CHECK(allocations == 0);
#endif
  }
  const long encode_allocations = CountAllocations([&] { ok = encode.Run().ok(); });
  REQUIRE(ok);
#if ROAM_TEST_COUNT_MALLOC
  CHECK(encode_allocations == 0);
#endif
  // A failing Validate may allocate its message; it must still not touch the workspace.
  evaluate.queries = {};
  CHECK(evaluate.Run().code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("ndf alloc: encode, evaluate and gradient allocate nothing after warm-up") {
  SUBCASE("default sizes") { CheckNoAllocations({}); }
  SUBCASE("paper-sized decoder (H = 256, K = 128)") {
    ndf::NdfConfig config;
    config.hidden = 256;
    config.latent = 128;
    CheckNoAllocations(config);
  }
  SUBCASE("farthest-point reduction and normalisations (the shipped model's path)") {
    ndf::NdfConfig config;
    config.encode_points = 512;
    config.pooled_normalisation = config.latent_normalisation = true;
    CheckNoAllocations(config);
  }
}

TEST_CASE("ndf alloc: one goal-pose energy + gradient evaluation (every term on) allocates nothing after Prepare") {
  const ndf::NdfModel model = test::RandomModel(5);
  const std::vector<math::Vec3> cloud = test::SeatCloud(600, 3);
  const ndf::ObjectLatent object = test::Encode(model, cloud);
  std::vector<gps::SpdQuery> queries;
  REQUIRE(gps::BuildSpdQueries(CanonicalSkeleton(), {}, object.norm.scale, &queries).ok());
  gps::SpdPose pose;
  pose.root_translation = math::Vec3(0.0f, 0.6f, 0.0f);
  std::vector<float> reference;
  const Status described = gps::ComputeSpdDescriptors(model, object, queries, pose, &reference);
  REQUIRE_MESSAGE(described.ok(), described.message);
  // Every term on, as in the service's final stage.
  gps::SpdPriors priors;
  gps::CanonicalJointPositions(pose.rotations, priors.canonical_reference);
  priors.planted_sole_height = {0.0f, 0.0f};
  gps::SpdWeights weights;
  weights.floor = weights.angle_limits = weights.pose_prior = weights.clearance = weights.foot_contact = weights.footprint = 1.0f;
  gps::SpdEnergy energy;
  REQUIRE(energy.Prepare(&model, &object, queries, reference, &priors, cloud).ok());
  pose.rotations[kSpine].x() = 0.2f;
  gps::SpdTerms terms;
  gps::SpdPose gradient;
  REQUIRE(energy.Evaluate(pose, weights, &terms, &gradient).ok());  // warm-up
  CHECK(CountAllocations([&] { REQUIRE(energy.Evaluate(pose, weights, &terms, &gradient).ok()); }) == 0);
  CHECK(terms.descriptor > 0.0f);
  CHECK(terms.prior > 0.0f);
}

}  // namespace
}  // namespace roam
