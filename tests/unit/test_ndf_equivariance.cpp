// NDF symmetry (docs/ndf.md §5): for any rotation R and translation t, encoding R·X + t and
// querying R·q + t gives the same logits and descriptors, and every latent vector rotates.
#include <doctest/doctest.h>

#include "test_ndf_support.h"

namespace roam {
namespace {

using test::Encode;
using test::Evaluate;

std::vector<math::Vec3> Transformed(const std::vector<math::Vec3>& points, const math::Mat3& R, const math::Vec3& t) {
  std::vector<math::Vec3> out;
  for (const math::Vec3& p : points) out.push_back(R * p + t);
  return out;
}

TEST_CASE("ndf: random weights give non-trivial activations (guards the other tests' meaning)") {
  const ndf::NdfModel model = test::RandomModel(11);
  const std::vector<math::Vec3> cloud = test::SeatCloud(1000, 3);
  std::mt19937_64 rng(5);
  const std::vector<math::Vec3> queries = test::QueriesAround(cloud, 200, rng);
  const ndf::ObjectLatent latent = Encode(model, cloud);
  ndf::NdfQueryWorkspace workspace;
  REQUIRE(workspace.Prepare(model.config, 200).ok());
  const test::Evaluation e = Evaluate(model, latent, queries, &workspace);
  // Both leaky-ReLU branches are used in every block.
  const Eigen::MatrixXf pre = workspace.pre_activations().leftCols(200);
  const float positive = (pre.array() > 0.0f).cast<float>().mean();
  MESSAGE("|z| = " << latent.z.norm() << ", |x0 latent part| " << workspace.features().block(1, 0, 128, 200).norm() / std::sqrt(200.0f) << ", positive pre-activations " << positive << ", pre rms "
                   << std::sqrt(pre.squaredNorm() / pre.size()) << ", logit[0..2] " << e.logits[0] << " " << e.logits[1] << " " << e.logits[2]);
  CHECK(positive > 0.2f);
  CHECK(positive < 0.8f);
  float logit_min = e.logits[0], logit_max = e.logits[0];
  for (const float l : e.logits) {
    logit_min = std::min(logit_min, l);
    logit_max = std::max(logit_max, l);
  }
  CHECK(logit_max - logit_min > 0.1f);  // the field varies over space
  CHECK(std::abs(logit_max) < 100.0f);
}

// Encoding R·X + t and querying R·q + t reproduces the untransformed descriptors (within
// 1e-4), logits and (rotated) latent (within `relative` of their size) for three random
// rigid motions.
void CheckEquivariance(const ndf::NdfModel& model, const std::vector<math::Vec3>& cloud, uint64_t seed, float relative = 1e-4f) {
  std::mt19937_64 rng(100 + seed);
  const std::vector<math::Vec3> queries = test::QueriesAround(cloud, 64, rng);
  const ndf::ObjectLatent latent = Encode(model, cloud);
  const test::Evaluation base = Evaluate(model, latent, queries);
  for (int trial = 0; trial < 3; ++trial) {
    const math::Mat3 R = test::RandomRotation(rng);
    const math::Vec3 t = test::RandomVector(rng, 2.0f);
    const ndf::ObjectLatent moved = Encode(model, Transformed(cloud, R, t));
    const test::Evaluation e = Evaluate(model, moved, Transformed(queries, R, t));
    CAPTURE(seed);
    CAPTURE(trial);
    CHECK(test::MaxAbsDifference(e.descriptors, base.descriptors) <= 1e-4f);
    CHECK(test::MaxAbsDifference(e.logits, base.logits) <= relative * std::max(1.0f, test::MaxAbs(base.logits)));
    // z_a -> R z_a: rows of z are latent vectors, so z' = z Rᵀ.
    const float latent_error = (moved.z - latent.z * R.transpose()).cwiseAbs().maxCoeff();
    CHECK(latent_error <= relative * std::max(1.0f, latent.z.cwiseAbs().maxCoeff()));
    CHECK((moved.norm.centre - (R * latent.norm.centre + t)).norm() < 1e-4f);
    CHECK(moved.norm.scale == doctest::Approx(latent.norm.scale).epsilon(1e-5));
    // Control: moving the object but not the queries must change the field far beyond
    // the tolerance, or the checks above would pass for a field that ignores the object.
    const test::Evaluation stale = Evaluate(model, moved, Transformed(queries, math::Mat3::Identity(), t));
    CHECK(test::MaxAbsDifference(stale.descriptors, base.descriptors) > 1e-2f);
    CHECK(test::MaxAbsDifference(stale.logits, base.logits) > 1e-2f);
  }
}

TEST_CASE("ndf: descriptors, logits and latent are SE(3)-equivariant (random weights)") {
  const std::vector<math::Vec3> cloud = test::SeatCloud(1000, 21);
  for (const uint64_t seed : {1u, 2u, 3u}) CheckEquivariance(test::RandomModel(seed), cloud, seed);
  ndf::NdfConfig normalised;  // the pooled and latent normalisations of docs/ndf.md §4
  normalised.pooled_normalisation = normalised.latent_normalisation = true;
  // The normalisations divide small pooled means (large per-point terms that nearly cancel) by
  // their own size, which scales float rounding up with them: measured up to 3.5e-4 relative
  // on the latent and logits with these random weights; descriptors stay within 1e-4.
  for (const uint64_t seed : {4u, 5u}) {
    CheckEquivariance(test::RandomModel(seed, test::kTestWeightScale, normalised), cloud, seed, 1e-3f);
  }
}

TEST_CASE("ndf: the shipped trained model is SE(3)-equivariant") {
  ndf::NdfModel model;
  if (!test::LoadShippedNdf(&model)) return;
  // Normalised like the random case above (measured latent error 2.5e-4 relative); the
  // descriptors, which goal poses use, are held to 1e-4.
  for (const uint64_t seed : {6u, 7u}) CheckEquivariance(model, test::SeatCloud(1000, 22 + seed), seed, 1e-3f);
}

TEST_CASE("ndf: the k-NN edge feature makes a centred cloud's latent non-zero") {
  const ndf::NdfModel model = test::RandomModel(7);
  for (const auto& cloud : {test::SeatCloud(800, 4), test::BoxCloud(800, 5, {0.6f, 0.4f, 0.3f})}) {
    const ndf::ObjectLatent latent = Encode(model, cloud);
    CHECK(latent.z.norm() > 0.5f);
    // The same model with W_pos, U_pos acting on channel 1 (x_i) alone — the bare point as
    // input — makes every layer linear in x_i and the centred cloud encodes to zero: this is
    // what the test above would see without the edge feature.
    ndf::NdfModel bare = model;
    for (auto* m : {&bare.weights.enc_pos_W, &bare.weights.enc_pos_U}) {
      m->col(0).setZero();
      m->col(2).setZero();
    }
    const ndf::ObjectLatent flat = Encode(bare, cloud);
    MESSAGE("|z| edge feature " << latent.z.norm() << ", bare point " << flat.z.norm());
    // Not exactly zero: ε in VN-LeakyReLU's t/(‖d‖²+ε) makes a channel whose direction weights
    // nearly cancel (‖d‖² ~ ε) non-linear; measured 3–6 % of the edge-feature latent.
    CHECK(flat.z.norm() < 0.15f * latent.z.norm());
  }
}

}  // namespace
}  // namespace roam
