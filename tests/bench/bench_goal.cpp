// Goal-pose timings with the shipped bundle on the test chair (tests/data/seats): one whole
// goal pose (encode + solve, the service's default settings) on 1 and 2 threads, one energy
// evaluation, and the latency of roam_goal_cancel on a running request through the C ABI.
// Medians and p90 come from --benchmark_repetitions (docs/performance.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "bench_goal_setup.h"
#include "ndf/ndf_encoder.h"
#include "roam.h"

namespace {

using namespace roam;

using bench::kBundle;
using bench::kChair;

const bench::GoalSetup& Setup() { return bench::SharedGoalSetup(); }

// Arg: threads for the yaw-start screening.
void BM_GoalPose(benchmark::State& state) {
  const bench::GoalSetup& s = Setup();
  gps::GoalOptions options = gps::DefaultGoalOptions();
  options.threads = static_cast<int>(state.range(0));
  gps::SpdEnergy energy;
  int iterations = 0;
  for (auto _ : state) {
    ndf::ObjectLatent latent;
    gps::GoalResult result;
    if (!ndf::EncodeCloud(s.model, s.cloud, &latent).ok()) std::abort();
    if (!gps::SolveGoalPose(s.model, s.reference, latent, s.cloud, options, &energy, &result).ok()) std::abort();
    iterations = result.iterations;
    benchmark::DoNotOptimize(result.pose.root_translation);
  }
  state.counters["optimiser_iterations"] = iterations;
}
BENCHMARK(BM_GoalPose)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// One evaluation of the service's final-stage energy (every term) with its gradient.
void BM_GoalEnergyIteration(benchmark::State& state) {
  const bench::GoalSetup& s = Setup();
  ndf::ObjectLatent latent;
  if (!ndf::EncodeCloud(s.model, s.cloud, &latent).ok()) std::abort();
  gps::SpdEnergy energy;
  if (!energy.Prepare(&s.model, &latent, s.reference.queries, s.reference.descriptors, &s.reference.priors, s.cloud).ok()) std::abort();
  const gps::SpdWeights weights = gps::DefaultGoalOptions().schedule.stages.back().weights;
  gps::SpdTerms terms;
  gps::SpdPose gradient;
  for (auto _ : state) {
    if (!energy.Evaluate(s.reference.source.pose, weights, &terms, &gradient).ok()) std::abort();
    benchmark::DoNotOptimize(gradient.root_translation);
  }
  state.counters["queries"] = static_cast<double>(s.reference.queries.size());
}
BENCHMARK(BM_GoalEnergyIteration)->Unit(benchmark::kMillisecond);

// Time from roam_goal_cancel on a running request to the request having ended (the target is
// 50 ms). Each iteration submits, lets the solve run for 50 ms, cancels and waits.
void BM_GoalCancelLatency(benchmark::State& state) {
  roam_context_desc desc = roam_context_desc_default();
  desc.bundle_path = kBundle.c_str();
  roam_context* ctx = nullptr;
  if (roam_context_create(&desc, &ctx) != ROAM_OK) std::abort();
  roam_object_desc od = roam_object_desc_default();
  od.mesh_path = kChair.c_str();
  roam_object object{};
  if (roam_object_create(ctx, &od, &object) != ROAM_OK) std::abort();
  for (auto _ : state) {
    roam_goal_desc gd = roam_goal_desc_default();
    gd.object = object;
    roam_goal_ticket ticket{};
    if (roam_goal_submit(ctx, &gd, &ticket) != ROAM_OK) std::abort();
    roam_goal_wait(ctx, ticket, 50, nullptr);  // times out: the solve is running
    const auto start = std::chrono::steady_clock::now();
    roam_goal_cancel(ctx, ticket);
    if (roam_goal_wait(ctx, ticket, 5000, nullptr) != ROAM_ERROR_CANCELLED) std::abort();
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    roam_goal_release(ctx, ticket);
  }
  roam_context_destroy(ctx);
}
BENCHMARK(BM_GoalCancelLatency)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
