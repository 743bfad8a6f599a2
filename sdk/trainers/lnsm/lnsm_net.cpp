#include "lnsm/lnsm_net.h"

#include <cmath>

#include "common/tensor_data.h"

namespace roam::train {
namespace {

namespace F = torch::nn::functional;

// y[b] = sum_e gate[b, e] * (W[e] x[b] + bias[e]): all experts in one product, then mixed.
torch::Tensor Blended(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& bias, const torch::Tensor& gate) {
  const int64_t E = w.size(0), O = w.size(1);
  const torch::Tensor all = torch::matmul(x, w.reshape({E * O, w.size(2)}).t()).view({x.size(0), E, O});
  return (all * gate.unsqueeze(2)).sum(1) + torch::matmul(gate, bias);
}

torch::Tensor ExpertWeights(int64_t E, int64_t out, int64_t in) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  return torch::empty({E, out, in}).uniform_(-bound, bound);
}

}  // namespace

LnsmNetImpl::LnsmNetImpl(const lnsm::LnsmConfig& c, double dropout_p) : config(c), dropout(dropout_p) {
  const int H = c.encoder_hidden, G = c.gating_hidden, E = c.experts, X = c.expert_hidden;
  frame1 = register_module("frame1", torch::nn::Linear(c.frame_input, H));
  frame2 = register_module("frame2", torch::nn::Linear(H, H));
  goal1 = register_module("goal1", torch::nn::Linear(c.goal_input, H));
  goal2 = register_module("goal2", torch::nn::Linear(H, H));
  gate1 = register_module("gate1", torch::nn::Linear(c.gating_input, G));
  gate2 = register_module("gate2", torch::nn::Linear(G, G));
  gate3 = register_module("gate3", torch::nn::Linear(G, E));
  w1 = register_parameter("w1", ExpertWeights(E, X, 2 * H));
  b1 = register_parameter("b1", torch::zeros({E, X}));
  w2 = register_parameter("w2", ExpertWeights(E, X, X));
  b2 = register_parameter("b2", torch::zeros({E, X}));
  w3 = register_parameter("w3", ExpertWeights(E, c.output, X));
  b3 = register_parameter("b3", torch::zeros({E, c.output}));
}

torch::Tensor LnsmNetImpl::forward(const torch::Tensor& frame, const torch::Tensor& goal, const torch::Tensor& gating,
                                   torch::Tensor* gate_out) {
  auto drop = [this](const torch::Tensor& t) { return F::dropout(t, F::DropoutFuncOptions().p(dropout).training(is_training())); };
  const torch::Tensor hf = torch::elu(frame2(drop(torch::elu(frame1(drop(frame))))));
  const torch::Tensor hg = torch::elu(goal2(drop(torch::elu(goal1(drop(goal))))));
  const torch::Tensor gate = torch::softmax(gate3(torch::elu(gate2(torch::elu(gate1(gating))))), 1);
  if (gate_out) *gate_out = gate;
  torch::Tensor z = drop(torch::cat({hf, hg}, 1));
  z = drop(torch::elu(Blended(z, w1, b1, gate)));
  z = drop(torch::elu(Blended(z, w2, b2, gate)));
  return Blended(z, w3, b3, gate);
}

bundle::ModelData LnsmModelData(LnsmNet& net, const LnsmNormalisation& n, const std::string& name) {
  const lnsm::LnsmConfig& c = net->config;
  bundle::ModelData m;
  m.name = name;
  m.kind = "lnsm";
  m.config.SetInt("frame_input", c.frame_input);
  m.config.SetInt("goal_input", c.goal_input);
  m.config.SetInt("gating_input", c.gating_input);
  m.config.SetInt("output", c.output);
  m.config.SetInt("encoder_hidden", c.encoder_hidden);
  m.config.SetInt("gating_hidden", c.gating_hidden);
  m.config.SetInt("experts", c.experts);
  m.config.SetInt("expert_hidden", c.expert_hidden);
  m.config.SetFloat("frame_rate", 30.0);
  const std::map<std::string, torch::Tensor> by_name = {
      {"norm.frame.mean", n.frame_mean},   {"norm.frame.std", n.frame_std},       {"norm.goal.mean", n.goal_mean},
      {"norm.goal.std", n.goal_std},       {"norm.gating.mean", n.gating_mean},   {"norm.gating.std", n.gating_std},
      {"norm.output.mean", n.output_mean}, {"norm.output.std", n.output_std},     {"frame.fc1.W", net->frame1->weight},
      {"frame.fc1.b", net->frame1->bias},  {"frame.fc2.W", net->frame2->weight},  {"frame.fc2.b", net->frame2->bias},
      {"goal.fc1.W", net->goal1->weight},  {"goal.fc1.b", net->goal1->bias},      {"goal.fc2.W", net->goal2->weight},
      {"goal.fc2.b", net->goal2->bias},    {"gating.fc1.W", net->gate1->weight},  {"gating.fc1.b", net->gate1->bias},
      {"gating.fc2.W", net->gate2->weight}, {"gating.fc2.b", net->gate2->bias},   {"gating.fc3.W", net->gate3->weight},
      {"gating.fc3.b", net->gate3->bias},  {"experts.fc1.W", net->w1},            {"experts.fc1.b", net->b1},
      {"experts.fc2.W", net->w2},          {"experts.fc2.b", net->b2},            {"experts.fc3.W", net->w3},
      {"experts.fc3.b", net->b3},
  };
  for (const lnsm::TensorSpec& spec : lnsm::LnsmTensorSpecs(c)) {
    m.tensors.push_back(ToTensorData(spec.name, by_name.at(spec.name)));
    m.tensors.back().shape = spec.shape;  // the runtime's shapes (equal element counts)
  }
  return m;
}

}  // namespace roam::train
