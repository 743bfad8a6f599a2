// l-NSM step (runtime/lnsm) on one core: one character, and batches of 8, 64, 256, against the
// network's multiply-add count and the machine's measured sgemm rate (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cstdio>

#include "lnsm/lnsm_features.h"
#include "lnsm/lnsm_network.h"

namespace {

using namespace roam;

const lnsm::LnsmModel* ShippedModel() {
  static lnsm::LnsmModel model;
  static const bool loaded = lnsm::LoadLnsmModelFile(std::string(ROAM_SDK_DIR) + "/models/roam_default.roam", &model).ok();
  return loaded ? &model : nullptr;
}

void BM_LnsmStep(benchmark::State& state) {
  const lnsm::LnsmModel* m = ShippedModel();
  if (!m || m->parity_inputs.rows() == 0) return state.SkipWithError("the shipped bundle has no lnsm model");
  const int n = static_cast<int>(state.range(0));
  lnsm::RowMatrixXf cycled(n, m->parity_inputs.cols()), out;
  for (int i = 0; i < n; ++i) cycled.row(i) = m->parity_inputs.row(i % m->parity_inputs.rows());
  const lnsm::LnsmInputRows rows = lnsm::LnsmInputRows::Split(cycled);
  lnsm::LnsmWorkspace w;
  if (!w.Allocate(*m, n).ok()) return state.SkipWithError("workspace");
  const lnsm::LnsmStepJob job = rows.Job(*m, &w, &out);
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(out.data());
  }
  const double flops = 2.0 * static_cast<double>(m->MultiplyAddsPerStep()) * n;
  state.counters["GFLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
  state.counters["us_per_character"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["MFLOP_per_character"] = 2.0 * m->MultiplyAddsPerStep() / 1e6;
}
BENCHMARK(BM_LnsmStep)->Arg(1)->Arg(8)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

// The machine's single-precision GEMM rate through Eigen with this build's flags: the ceiling
// the batched step is measured against.
void BM_EigenSgemm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * n * n * n, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_EigenSgemm)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
