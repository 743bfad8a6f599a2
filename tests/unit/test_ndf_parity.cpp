// Eigen runtime vs the libtorch trainer on vectors the trainer stored (kind "ndf_parity"):
// the same weights, cloud and queries must give the same latent, logits and descriptors.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bundle/bundle_io.h"
#include "ndf/ndf.h"
#include "ndf/ndf_bundle.h"
#include "test_ndf_support.h"
#include "test_paths.h"

using namespace roam;

namespace {

std::vector<math::Vec3> Points(const bundle::TensorData& t) {
  std::vector<math::Vec3> out;
  for (size_t i = 0; i + 2 < t.data.size(); i += 3) out.emplace_back(t.data[i], t.data[i + 1], t.data[i + 2]);
  return out;
}

// Largest |a - b| / max(1, |b|): absolute for the unit-sized descriptors, relative for larger values.
float WorstDifference(std::span<const float> a, std::span<const float> b) {
  REQUIRE(a.size() == b.size());
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0f, std::abs(b[i])));
  return worst;
}

void CheckParity(const std::string& path) {
  bundle::ModelBundle file;
  const Status read = bundle::ReadBundleFile(path, &file);
  REQUIRE_MESSAGE(read.ok(), read.message);
  const bundle::ModelData* weights = nullptr;
  const bundle::ModelData* vectors = nullptr;
  REQUIRE(file.GetModelByKind("ndf", &weights).ok());
  REQUIRE(file.GetModelByKind("ndf_parity", &vectors).ok());
  ndf::NdfModel model;
  const Status loaded = ndf::LoadNdfModel(*weights, &model);
  REQUIRE_MESSAGE(loaded.ok(), loaded.message);

  const auto cloud = Points(*vectors->FindTensor("cloud_world"));
  const auto queries = Points(*vectors->FindTensor("queries_world"));
  REQUIRE(cloud.size() >= 100);
  REQUIRE(!queries.empty());
  ndf::ObjectLatent latent;
  REQUIRE(ndf::EncodeCloud(model, cloud, &latent).ok());
  std::vector<float> z(latent.z.data(), latent.z.data() + latent.z.size());  // row-major K x 3
  CHECK(WorstDifference(z, vectors->FindTensor("latent")->data) <= 1e-4f);

  ndf::NdfQueryWorkspace workspace;
  REQUIRE(workspace.Prepare(model.config, static_cast<int>(queries.size())).ok());
  std::vector<float> logits(queries.size()), descriptors(queries.size() * model.config.DescriptorDim());
  ndf::NdfEvaluateJob job{&model, &latent, queries, &workspace, logits, descriptors};
  REQUIRE(job.Run().ok());
  const float logit_error = WorstDifference(logits, vectors->FindTensor("logits")->data);
  const float descriptor_error = WorstDifference(descriptors, vectors->FindTensor("descriptors")->data);
  MESSAGE(path << ": worst logit difference " << logit_error << ", worst descriptor difference " << descriptor_error);
  CHECK(logit_error <= 1e-4f);
  CHECK(descriptor_error <= 1e-4f);
}

}  // namespace

TEST_CASE("ndf parity: Eigen matches libtorch on the trainer's vectors (random weights)") {
  CheckParity(test::TestDataPath("ndf/parity_random.roam"));
}

TEST_CASE("ndf parity: with the pooled and latent normalisations (random weights)") {
  CheckParity(test::TestDataPath("ndf/parity_random_normalised.roam"));
}

TEST_CASE("ndf parity: the shipped model matches its own stored vectors") {
  const std::string shipped = test::ShippedBundleOrSkip();
  if (!shipped.empty()) CheckParity(shipped);
}

TEST_CASE("ndf bundle loader rejects other kinds and broken models") {
  bundle::ModelBundle file;
  REQUIRE(bundle::ReadBundleFile(test::TestDataPath("ndf/parity_random.roam"), &file).ok());
  const bundle::ModelData* weights = nullptr;
  REQUIRE(file.GetModelByKind("ndf", &weights).ok());
  ndf::NdfModel model;
  bundle::ModelData wrong_kind = *weights;
  wrong_kind.kind = "lnsm";
  CHECK(ndf::LoadNdfModel(wrong_kind, &model).code == ROAM_ERROR_UNSUPPORTED);
  bundle::ModelData missing = *weights;
  missing.tensors.pop_back();
  CHECK(ndf::LoadNdfModel(missing, &model).code == ROAM_ERROR_PARSE);
  bundle::ModelData other_rule = *weights;
  other_rule.config.SetString("normalisation", "bounding_box");
  CHECK(ndf::LoadNdfModel(other_rule, &model).code == ROAM_ERROR_UNSUPPORTED);
  bundle::ModelData bad_flag = *weights;
  bad_flag.config.SetInt("pooled_normalisation", 2);
  CHECK(ndf::LoadNdfModel(bad_flag, &model).code == ROAM_ERROR_PARSE);
  bundle::ModelData bad_shape = *weights;
  bad_shape.tensors.front().shape = {1, static_cast<int32_t>(bad_shape.tensors.front().data.size())};
  CHECK(ndf::LoadNdfModel(bad_shape, &model).code == ROAM_ERROR_PARSE);
  CHECK(ndf::LoadNdfModel(*weights, &model).ok());
}
