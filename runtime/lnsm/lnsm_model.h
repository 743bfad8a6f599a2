// The l-NSM network's sizes and weights as the runtime holds them, read from a bundle model
// of kind "lnsm" (docs/lnsm.md §3 lists every tensor). Written by sdk/trainers/lnsm.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "bundle/model_bundle.h"
#include "common/status.h"

namespace roam::lnsm {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct LnsmConfig {
  int frame_input = 0, goal_input = 0, gating_input = 0, output = 0;  // must match lnsm_features.h
  int encoder_hidden = 256;  // frame and goal encoders: input -> H -> H, ELU
  int gating_hidden = 128;   // gating: input -> G -> G -> experts, softmax
  int experts = 10;
  int expert_hidden = 256;   // experts: 2H -> X -> X -> output, blended by the gate
  Status Validate() const;   // positive sizes, feature sizes of this build
};

struct Dense {
  RowMatrixXf W;      // out x in
  Eigen::VectorXf b;  // out
};

// One blended layer: the E experts' matrices stacked (E*out x in), so a single product
// computes every expert's output and the gate mixes them afterwards.
struct ExpertLayer {
  int out = 0;
  RowMatrixXf W;      // (E * out) x in; rows e*out .. e*out+out-1 are expert e
  RowMatrixXf b;      // E x out
};

struct LnsmModel {
  LnsmConfig config;
  // Normalisation: network input = (x - mean) / std, output = y * std + mean.
  Eigen::VectorXf frame_mean, frame_std, goal_mean, goal_std, gating_mean, gating_std, output_mean, output_std;
  Dense frame1, frame2, goal1, goal2, gate1, gate2, gate3;
  ExpertLayer expert1, expert2, expert3;
  // Stored by the trainer: raw inputs (frame | goal | gating) and libtorch's outputs.
  RowMatrixXf parity_inputs, parity_outputs;

  int ParameterCount() const;
  // Multiply-adds of one character step (the experts count once each, as computed).
  int64_t MultiplyAddsPerStep() const;
};

// Validates config and every tensor's shape and finiteness; ROAM_ERROR_PARSE naming the
// tensor otherwise. Parity tensors are optional.
Status LoadLnsmModel(const bundle::ModelData& data, LnsmModel* out);

// ReadBundleFile, the bundle's first model of kind "lnsm" (ROAM_ERROR_UNSUPPORTED naming what
// the bundle holds when there is none), then LoadLnsmModel.
Status LoadLnsmModelFile(const std::string& bundle_path, LnsmModel* out);

// The tensor names and shapes a model of `config` has (for the exporter and docs).
struct TensorSpec {
  std::string name;
  std::vector<int32_t> shape;
};
std::vector<TensorSpec> LnsmTensorSpecs(const LnsmConfig& config);

}  // namespace roam::lnsm
