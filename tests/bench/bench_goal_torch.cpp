// The same goal-pose optimisation step two ways, in one binary: the runtime's Eigen energy
// with hand-written gradients, and libtorch autograd over the same network weights, queries,
// reference descriptors and pose parameters (sdk/trainers/gps/spd_torch.h). The paper's
// terms only (E_d, E_f, E_a, E_r: our extra terms have no libtorch twin). Each benchmark
// iteration is 50 optimiser steps (energy, gradient, Adam).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <string>

#include "bench_goal_setup.h"
#include "bundle/bundle_io.h"
#include "gps/spd_torch.h"
#include "ndf/ndf_encoder.h"
#include "ndf/ndf_load.h"

namespace {

using namespace roam;

constexpr int kSteps = 50;

// The shared goal setup, plus the same weights as a libtorch net and the chair's latent.
struct TorchSetup {
  const bench::GoalSetup& goal = bench::SharedGoalSetup();
  const ndf::NdfModel& model = goal.model;
  const gps::PreparedReference& reference = goal.reference;
  const std::vector<math::Vec3>& cloud = goal.cloud;
  train::NdfNet net{nullptr};
  ndf::ObjectLatent latent;
  gps::SpdWeights weights;  // the final stage's paper terms

  TorchSetup() {
    bundle::ModelBundle bundle;
    const bundle::ModelData* ndf_data = nullptr;
    if (!bundle::ReadBundleFile(bench::kBundle, &bundle).ok() || !bundle.GetModelByKind("ndf", &ndf_data).ok() ||
        !train::LoadNdfNet(*ndf_data, &net).ok() || !ndf::EncodeCloud(model, cloud, &latent).ok()) {
      std::abort();
    }
    weights = gps::DefaultGoalOptions().schedule.stages.back().weights;
    weights.clearance = weights.foot_contact = weights.footprint = weights.support = 0.0f;
  }
};

const TorchSetup& Setup() {
  static const TorchSetup setup;
  return setup;
}

void BM_GoalStepsEigen(benchmark::State& state) {
  const TorchSetup& s = Setup();
  gps::SpdEnergy energy;
  if (!energy.Prepare(&s.model, &s.latent, s.reference.queries, s.reference.descriptors, &s.reference.priors, s.cloud).ok()) std::abort();
  gps::SpdOptimizerOptions options;
  gps::SpdStage stage;
  stage.iterations = kSteps;
  stage.weights = s.weights;
  options.stages = {stage};
  for (auto _ : state) {
    gps::SpdResult result;
    if (!gps::OptimizeSpdPose(energy, s.reference.source.pose, options, &result).ok()) std::abort();
    benchmark::DoNotOptimize(result.pose.root_translation);
  }
  state.counters["s_per_step"] = benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GoalStepsEigen)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: libtorch intra-op threads.
void BM_GoalStepsTorch(benchmark::State& state) {
  const TorchSetup& s = Setup();
  torch::set_num_threads(static_cast<int>(state.range(0)));
  train::TorchSpdEnergy energy(s.net, s.latent, s.reference);
  for (auto _ : state) {
    train::TorchSpdOptimizer optimizer(&energy, s.reference.source.pose);
    float e = 0.0f;
    for (int i = 0; i < kSteps; ++i) e = optimizer.Step(s.weights);
    benchmark::DoNotOptimize(e);
  }
  state.counters["s_per_step"] = benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GoalStepsTorch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The two energies agree at the reference pose and at a displaced one (a check, printed).
void BM_GoalEnergyAgreement(benchmark::State& state) {
  const TorchSetup& s = Setup();
  gps::SpdEnergy eigen;
  if (!eigen.Prepare(&s.model, &s.latent, s.reference.queries, s.reference.descriptors, &s.reference.priors, s.cloud).ok()) std::abort();
  train::TorchSpdEnergy torch_energy(s.net, s.latent, s.reference);
  gps::SpdPose pose = s.reference.source.pose;
  pose.root_translation += math::Vec3(0.05f, 0.03f, -0.04f);
  pose.rotations[kLeftLeg] += math::Vec3(0.2f, 0.0f, 0.1f);
  gps::SpdTerms terms;
  float torch_value = 0.0f;
  for (auto _ : state) {
    if (!eigen.Evaluate(pose, s.weights, &terms, nullptr).ok()) std::abort();
    torch::NoGradGuard no_grad;
    torch::Tensor t = torch::tensor({pose.root_translation.x(), pose.root_translation.y(), pose.root_translation.z()});
    torch::Tensor r = torch::empty({kCanonicalJointCount, 3});
    for (int j = 0; j < kCanonicalJointCount; ++j) {
      for (int a = 0; a < 3; ++a) r[j][a] = pose.rotations[j][a];
    }
    torch_value = torch_energy.Evaluate(t, r, s.weights).item<float>();
  }
  state.counters["eigen_energy"] = terms.Total();
  state.counters["torch_energy"] = torch_value;
}
BENCHMARK(BM_GoalEnergyAgreement)->Iterations(1);

}  // namespace
