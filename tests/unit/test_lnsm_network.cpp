// The l-NSM runtime step (runtime/lnsm): parity with libtorch on the shipped model's stored
// vectors, batched = single, no allocation per step, refusals of bad models and jobs.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "allocation_counter.h"
#include "bundle/bundle_io.h"
#include "common/random.h"
#include "lnsm/lnsm_features.h"
#include "lnsm/lnsm_network.h"
#include "test_paths.h"

namespace {

using namespace roam;
using lnsm::RowMatrixXf;

const bundle::ModelData& ShippedLnsmData() {
  static const bundle::ModelBundle bundle = [] {
    bundle::ModelBundle b;
    const Status s = bundle::ReadBundleFile(test::SdkPath("models/roam_default.roam"), &b);
    REQUIRE_MESSAGE(s.ok(), s.message);
    return b;
  }();
  const bundle::ModelData* model = bundle.FindModelByKind("lnsm");
  REQUIRE_MESSAGE(model != nullptr, "the shipped bundle has no lnsm model");
  return *model;
}

const lnsm::LnsmModel& ShippedModel() {
  static const lnsm::LnsmModel model = [] {
    lnsm::LnsmModel m;
    const Status s = lnsm::LoadLnsmModel(ShippedLnsmData(), &m);
    REQUIRE_MESSAGE(s.ok(), s.message);
    return m;
  }();
  return model;
}

// Inputs for `n` characters: the stored parity rows, cycled, each nudged differently.
struct Batch {
  lnsm::LnsmInputRows rows;
  RowMatrixXf out;
  Batch(const lnsm::LnsmModel& m, int n, uint64_t seed) {
    Xoshiro256 rng(seed);
    RowMatrixXf cycled(n, m.parity_inputs.cols());
    for (int i = 0; i < n; ++i) {
      cycled.row(i) = m.parity_inputs.row(i % m.parity_inputs.rows());
      for (int k = 0; k < 8; ++k) cycled(i, static_cast<int>(rng.Below(lnsm::kFrameInputSize))) += rng.Uniform(-0.05f, 0.05f);
    }
    rows = lnsm::LnsmInputRows::Split(cycled);
    out.resize(n, lnsm::kOutputSize);
  }
  // A job over rows first .. first + count - 1.
  lnsm::LnsmStepJob Job(const lnsm::LnsmModel& m, lnsm::LnsmWorkspace* w, int first, int count) {
    lnsm::LnsmStepJob job;
    job.model = &m;
    job.workspace = w;
    job.count = count;
    job.frame_inputs = {rows.frame.row(first).data(), static_cast<size_t>(count) * lnsm::kFrameInputSize};
    job.goal_inputs = {rows.goal.row(first).data(), static_cast<size_t>(count) * lnsm::kGoalInputSize};
    job.gating_inputs = {rows.gating.row(first).data(), static_cast<size_t>(count) * lnsm::kGatingInputSize};
    job.outputs = {out.row(first).data(), static_cast<size_t>(count) * lnsm::kOutputSize};
    return job;
  }
};

}  // namespace

TEST_CASE("l-NSM: the Eigen step matches libtorch on the shipped model's stored vectors") {
  const lnsm::LnsmModel& m = ShippedModel();
  REQUIRE(m.parity_inputs.rows() >= 4);
  const int n = static_cast<int>(m.parity_inputs.rows());
  lnsm::LnsmWorkspace w;
  REQUIRE(w.Allocate(m, n).ok());
  const lnsm::LnsmInputRows rows = lnsm::LnsmInputRows::Split(m.parity_inputs);
  RowMatrixXf out;
  std::vector<float> gate(static_cast<size_t>(n) * m.config.experts);
  lnsm::LnsmStepJob job = rows.Job(m, &w, &out);
  job.expert_weights = gate;
  REQUIRE(job.Run());
  const float worst = (out - m.parity_outputs).cwiseAbs().maxCoeff();
  MESSAGE("max |Eigen - libtorch| = " << worst << " over " << out.size() << " outputs; " << m.ParameterCount()
                                      << " parameters, " << m.MultiplyAddsPerStep() << " multiply-adds per step");
  CHECK(worst <= 1e-4f);
  for (int i = 0; i < n; ++i) {
    float sum = 0.0f;
    for (int e = 0; e < m.config.experts; ++e) sum += gate[static_cast<size_t>(i) * m.config.experts + e];
    CHECK(sum == doctest::Approx(1.0f).epsilon(1e-5));
  }
}

TEST_CASE("l-NSM: a batch of 64 characters gives each character's single-step output") {
  const lnsm::LnsmModel& m = ShippedModel();
  Batch batch(m, 64, 3), single(m, 64, 3);
  lnsm::LnsmWorkspace many, one;
  REQUIRE(many.Allocate(m, 64).ok());
  REQUIRE(one.Allocate(m, 1).ok());
  REQUIRE(batch.Job(m, &many, 0, 64).Run());
  for (int i = 0; i < 64; ++i) REQUIRE(single.Job(m, &one, i, 1).Run());
  const float worst = (batch.out - single.out).cwiseAbs().maxCoeff();
  MESSAGE("batched vs single: max difference " << worst);
  CHECK(worst <= 1e-5f);
  CHECK((batch.out.row(0) - batch.out.row(1)).cwiseAbs().maxCoeff() > 1e-4f);  // different inputs, different outputs
}

TEST_CASE("l-NSM: a step allocates nothing once the workspace is allocated") {
  const lnsm::LnsmModel& m = ShippedModel();
  for (int count : {1, 8, 64}) {
    Batch batch(m, count, 5);
    lnsm::LnsmWorkspace w;
    REQUIRE(w.Allocate(m, 64).ok());
    lnsm::LnsmStepJob job = batch.Job(m, &w, 0, count);
    REQUIRE(job.Run());  // warm
    bool ok = true;
    const long allocations = test::CountAllocations([&] { ok = job.Run(); });
    CHECK(ok);
    if (test::kAllocationCounting) CHECK_MESSAGE(allocations == 0, count << " characters: " << allocations << " allocations");
  }
}

TEST_CASE("l-NSM: jobs with wrong sizes, workspaces or counts are refused") {
  const lnsm::LnsmModel& m = ShippedModel();
  Batch batch(m, 4, 1);
  lnsm::LnsmWorkspace w, small;
  REQUIRE(w.Allocate(m, 4).ok());
  REQUIRE(small.Allocate(m, 2).ok());
  CHECK(batch.Job(m, &w, 0, 4).Validate());
  CHECK_FALSE(batch.Job(m, &small, 0, 4).Run());  // over capacity
  lnsm::LnsmStepJob job = batch.Job(m, &w, 0, 4);
  job.outputs = job.outputs.first(10);
  CHECK_FALSE(job.Run());
  job = batch.Job(m, &w, 0, 4);
  job.expert_weights = std::span<float>(batch.out.data(), 3);  // neither empty nor count x experts
  CHECK_FALSE(job.Run());
  job = batch.Job(m, nullptr, 0, 4);
  CHECK_FALSE(job.Run());
  lnsm::LnsmModel other = m;  // a workspace belongs to the model it was allocated for
  CHECK_FALSE(batch.Job(other, &w, 0, 4).Run());
  CHECK(w.Allocate(m, 0).code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("l-NSM: the loader refuses wrong shapes, non-finite weights and foreign feature sizes") {
  const bundle::ModelData& good = ShippedLnsmData();
  lnsm::LnsmModel m;
  REQUIRE(lnsm::LoadLnsmModel(good, &m).ok());

  bundle::ModelData bad = good;
  for (auto& t : bad.tensors)
    if (t.name == "experts.fc2.W") t.shape[2] += 1, t.data.resize(t.ElementCount());
  Status s = lnsm::LoadLnsmModel(bad, &m);
  CHECK(s.code == ROAM_ERROR_PARSE);
  CHECK(s.message.find("experts.fc2.W") != std::string::npos);

  bad = good;
  for (auto& t : bad.tensors)
    if (t.name == "gating.fc1.b") t.data[0] = NAN;
  s = lnsm::LoadLnsmModel(bad, &m);
  CHECK(s.code == ROAM_ERROR_PARSE);
  CHECK(s.message.find("gating.fc1.b") != std::string::npos);

  bad = good;
  for (auto& t : bad.tensors)
    if (t.name == "norm.output.std") t.data[3] = 0.0f;
  CHECK(lnsm::LoadLnsmModel(bad, &m).code == ROAM_ERROR_PARSE);

  bad = good;
  bad.config.SetInt("frame_input", 427);
  s = lnsm::LoadLnsmModel(bad, &m);
  CHECK(s.code == ROAM_ERROR_PARSE);
  CHECK(s.message.find("feature sizes") != std::string::npos);

  bad = good;
  bad.config.entries.erase(bad.config.entries.begin());
  CHECK(lnsm::LoadLnsmModel(bad, &m).code == ROAM_ERROR_PARSE);
}

TEST_CASE("the shipped bundle stays under 40 MB") {
  const auto bytes = std::filesystem::file_size(test::SdkPath("models/roam_default.roam"));
  MESSAGE("sdk/models/roam_default.roam: " << bytes / 1e6 << " MB");
  CHECK(bytes < 40u * 1000 * 1000);
}
