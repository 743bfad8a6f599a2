// The goal-pose energy in libtorch with autograd: the reference the Eigen runtime's
// hand-written gradients are measured against (tests/bench/bench_goal_torch.cpp). Same terms
// as the paper: E_d (weighted mean L1 of the SPD), E_f, E_a, E_r; same pose parameters
// (root translation, one rotation vector per joint), same queries and reference descriptors.
#pragma once
#include <torch/torch.h>

#include "gps/goal_solver.h"
#include "ndf/ndf_net.h"

namespace roam::train {

class TorchSpdEnergy {
 public:
  // `latent` is the runtime's encoding of the target (the decoder is what the optimiser
  // differentiates; the encoder runs once per object).
  TorchSpdEnergy(NdfNet net, const ndf::ObjectLatent& latent, const gps::PreparedReference& reference);
  // The total energy at (translation (3), rotations (27, 3)); both may require grad.
  torch::Tensor Evaluate(const torch::Tensor& translation, const torch::Tensor& rotations, const gps::SpdWeights& weights);

 private:
  NdfNet net_;
  torch::Tensor latent_, centre_, reference_, query_offsets_, query_joints_, rest_offsets_, canonical_reference_, lower_, upper_;
  float scale_ = 1.0f;
  std::vector<int> parents_;
};

// One optimiser iteration as a goal-pose solve runs it: energy, backward, Adam step.
class TorchSpdOptimizer {
 public:
  TorchSpdOptimizer(TorchSpdEnergy* energy, const gps::SpdPose& start);
  float Step(const gps::SpdWeights& weights);

 private:
  TorchSpdEnergy* energy_;
  torch::Tensor translation_, rotations_;
  std::unique_ptr<torch::optim::Adam> adam_;
};

}  // namespace roam::train
