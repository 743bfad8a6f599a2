// The l-NSM network in libtorch, the same computation as runtime/lnsm/lnsm_network.cpp
// (docs/lnsm.md §3): frame and goal encoders, a gating network and gate-blended experts.
#pragma once
#include <torch/torch.h>

#include "bundle/model_bundle.h"
#include "lnsm/lnsm_model.h"

namespace roam::train {

struct LnsmNetImpl : torch::nn::Module {
  LnsmNetImpl(const lnsm::LnsmConfig& config, double dropout);
  // Normalised inputs [B, width] -> normalised output [B, output]; `gate` gets [B, experts].
  torch::Tensor forward(const torch::Tensor& frame, const torch::Tensor& goal, const torch::Tensor& gating,
                        torch::Tensor* gate = nullptr);

  lnsm::LnsmConfig config;
  double dropout;
  torch::nn::Linear frame1{nullptr}, frame2{nullptr}, goal1{nullptr}, goal2{nullptr};
  torch::nn::Linear gate1{nullptr}, gate2{nullptr}, gate3{nullptr};
  torch::Tensor w1, b1, w2, b2, w3, b3;  // experts: [E, out, in], [E, out]
};
TORCH_MODULE(LnsmNet);

// Normalisation statistics of the training set (std floored so constant features pass through).
struct LnsmNormalisation {
  torch::Tensor frame_mean, frame_std, goal_mean, goal_std, gating_mean, gating_std, output_mean, output_std;
};

// The network and its normalisation as a bundle model of kind "lnsm" (tensor names of
// lnsm::LnsmTensorSpecs).
bundle::ModelData LnsmModelData(LnsmNet& net, const LnsmNormalisation& norm, const std::string& name);

}  // namespace roam::train
