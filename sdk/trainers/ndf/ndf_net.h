// The NDF of docs/ndf.md in libtorch, for training. Layer for layer the same as the Eigen
// runtime (runtime/ndf/); parity vectors written by the trainer tie the two together.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>

namespace roam::train {

struct NdfSizes {
  int64_t knn_k = 16, channels = 32, encoder_blocks = 3, latent = 64, hidden = 128, decoder_blocks = 5;
  double leaky_slope = 0.2;
  // Divide the latent by its mean vector norm (rotation invariant), docs/ndf.md §4.
  bool latent_normalisation = false;
  bool pooled_normalisation = false;  // divide each pooled G by its mean channel norm
  int64_t encode_points = 0;          // clouds are reduced to this many points by farthest-point sampling (0: all)
};

// VN-LeakyReLU layer: feature weights W and direction weights U (both c_out x c_in, no bias:
// a bias would break rotation equivariance).
struct VnLeakyReluImpl : torch::nn::Module {
  VnLeakyReluImpl(int64_t in, int64_t out, double slope);
  // v: (3, ..., in) -> (3, ..., out): vector component first, channels last (ndf_net.cpp)
  torch::Tensor forward(const torch::Tensor& v);
  torch::Tensor W, U;
  double slope;
};
TORCH_MODULE(VnLeakyRelu);

struct NdfNetImpl : torch::nn::Module {
  explicit NdfNetImpl(const NdfSizes& sizes);
  // cloud: (B, N, 3) normalised -> latent (B, K, 3)
  torch::Tensor Encode(const torch::Tensor& cloud);
  // queries: (B, Q, 3) normalised; returns logits (B, Q); descriptor (B, Q, D) if wanted.
  torch::Tensor Decode(const torch::Tensor& latent, const torch::Tensor& queries, torch::Tensor* descriptor = nullptr);

  // Parameters under the tensor names of docs/ndf.md §6.
  std::map<std::string, torch::Tensor> NamedTensors();

  NdfSizes sizes;
  VnLeakyRelu pos{nullptr};
  std::vector<VnLeakyRelu> blocks;
  torch::Tensor out_W, latent_M;
  torch::nn::Linear dec_in{nullptr}, dec_out{nullptr};
  std::vector<torch::nn::Linear> fc1, fc2;
};
TORCH_MODULE(NdfNet);

}  // namespace roam::train
