// The shipped NDF (sdk/models/roam_default.roam) through the Eigen runtime, on procedural
// seats of the *test* seed range — never used in training nor in the trainer's validation.
// Occupancy IoU must reach the bar; the figures go in docs/ndf-model-card.md.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "ndf/ndf.h"
#include "seats/occupancy_dataset.h"
#include "test_ndf_support.h"

namespace roam {
namespace {

struct Counts {
  double intersection = 0, union_ = 0, correct = 0, empty = 0, total = 0;
  double Iou() const { return union_ > 0 ? intersection / union_ : 1.0; }
  void Add(bool predicted, bool truth) {
    intersection += predicted && truth;
    union_ += predicted || truth;
    correct += predicted == truth;
    empty += !truth;
    total += 1;
  }
};

TEST_CASE("shipped NDF: occupancy IoU on held-out procedural seats (Eigen runtime)") {
  ndf::NdfModel model;
  if (!test::LoadShippedNdf(&model)) return;
  // The trainer's query rule for this model (docs/ndf-model-card.md), random full rotations.
  sdk::ExampleOptions options;
  options.query_count = 2048;
  options.near_sigma_wide = 0.1f;
  options.near_sigma_narrow = 0.025f;
  options.rotation = sdk::ExampleRotation::kFull;
  options.cloud.min_count = std::max(options.cloud.min_count, model.config.encode_points);
  options.cloud.max_count = std::max(options.cloud.max_count, options.cloud.min_count);

  constexpr int kSeats = 48;
  Counts all, uniform;
  ndf::NdfQueryWorkspace workspace;
  REQUIRE(workspace.Prepare(model.config, options.query_count).ok());
  std::vector<float> logits(static_cast<size_t>(options.query_count));
  for (int i = 0; i < kSeats; ++i) {
    sdk::OccupancyExample e;
    REQUIRE(sdk::MakeProceduralExample(sdk::SeedOf(sdk::SeedSplit::kTest, i), options, &e).ok());
    // Back to world metres: the runtime normalises (and reduces) the cloud itself.
    std::vector<math::Vec3> cloud, queries;
    for (const auto& p : e.cloud) cloud.push_back(e.norm.centre + e.norm.scale * p);
    for (const auto& q : e.queries) queries.push_back(e.norm.centre + e.norm.scale * q);
    const ndf::ObjectLatent latent = test::Encode(model, cloud);
    ndf::NdfEvaluateJob job{&model, &latent, queries, &workspace, logits, {}};
    REQUIRE(job.Run().ok());
    for (size_t q = 0; q < queries.size(); ++q) {
      const bool predicted = logits[q] > 0.0f, truth = e.labels[q] != 0;
      all.Add(predicted, truth);
      if (static_cast<int>(q) >= e.near_query_count) uniform.Add(predicted, truth);
    }
  }
  MESSAGE(kSeats << " test-range seats: volumetric IoU (uniform queries) " << uniform.Iou() << ", IoU over all queries "
                 << all.Iou() << ", accuracy " << all.correct / all.total << " (all-empty " << all.empty / all.total << ")");
  CHECK(uniform.Iou() >= 0.6);
  CHECK(all.correct / all.total > all.empty / all.total + 0.05);  // clearly better than "empty everywhere"
  CHECK(all.Iou() >= 0.4);  // regression guard just under the measured figure (model card)
}

}  // namespace
}  // namespace roam
