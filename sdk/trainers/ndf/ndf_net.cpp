#include "ndf/ndf_net.h"

#include <cmath>

namespace roam::train {
namespace {

// Vector features are stored as (3, ..., C): the vector component first, channels last. Then
// every VN-linear is one large GEMM, and the per-channel dot products of VN-LeakyReLU sum
// three contiguous slabs instead of reducing a strided axis of 3 (several times faster).
// VN-linear: mixes channels, leaves the 3-vector axis alone. w: (out, in), v: (3, ..., in).
torch::Tensor VnLinear(const torch::Tensor& w, const torch::Tensor& v) { return torch::matmul(v, w.t()); }

// Variance 1/in, so a VN-linear keeps the mean vector norm (PyTorch's Linear default, 1/(3 in),
// shrinks it ≈0.58× per layer, leaving the latent and ⟨q', z⟩ tiny at the start).
torch::Tensor UniformInit(int64_t out, int64_t in) {
  const double bound = std::sqrt(3.0 / static_cast<double>(in));
  return torch::empty({out, in}).uniform_(-bound, bound);
}

}  // namespace

VnLeakyReluImpl::VnLeakyReluImpl(int64_t in, int64_t out, double slope_) : slope(slope_) {
  W = register_parameter("W", UniformInit(out, in));
  U = register_parameter("U", UniformInit(out, in));
}

torch::Tensor VnLeakyReluImpl::forward(const torch::Tensor& v) {
  const torch::Tensor q = VnLinear(W, v);
  const torch::Tensor d = VnLinear(U, v);
  const torch::Tensor dot = (q * d).sum(0, /*keepdim=*/true);
  const torch::Tensor d_norm2 = (d * d).sum(0, true);
  // alpha*q + (1-alpha)*r with r = q - [t<0] t/(|d|^2+eps) d, folded into one coefficient:
  // the same value as docs/ndf.md §3 with fewer full-size temporaries.
  const torch::Tensor coefficient = (1.0 - slope) * dot.clamp_max(0.0) / (d_norm2 + 1e-6);
  return q - coefficient * d;
}

NdfNetImpl::NdfNetImpl(const NdfSizes& s) : sizes(s) {
  pos = register_module("pos", VnLeakyRelu(3, s.channels, s.leaky_slope));
  for (int64_t b = 1; b <= s.encoder_blocks; ++b) {
    blocks.push_back(register_module("block" + std::to_string(b), VnLeakyRelu(2 * s.channels, s.channels, s.leaky_slope)));
  }
  out_W = register_parameter("out_W", UniformInit(s.latent, s.channels));
  latent_M = register_parameter("latent_M", UniformInit(s.latent, s.latent));
  dec_in = register_module("dec_in", torch::nn::Linear(1 + 2 * s.latent, s.hidden));
  for (int64_t b = 1; b <= s.decoder_blocks; ++b) {
    fc1.push_back(register_module("fc1_" + std::to_string(b), torch::nn::Linear(s.hidden, s.hidden)));
    fc2.push_back(register_module("fc2_" + std::to_string(b), torch::nn::Linear(s.hidden, s.hidden)));
  }
  dec_out = register_module("dec_out", torch::nn::Linear(s.hidden, 1));
}

torch::Tensor NdfNetImpl::Encode(const torch::Tensor& cloud) {
  const int64_t batch = cloud.size(0), n = cloud.size(1), k = sizes.knn_k;
  // k nearest neighbours, the point itself included (distance 0 sorts first).
  const torch::Tensor distances = torch::cdist(cloud, cloud);
  const torch::Tensor index = std::get<1>(distances.topk(k, /*dim=*/-1, /*largest=*/false, /*sorted=*/true));
  const torch::Tensor flat = (index + torch::arange(batch, index.options()).view({batch, 1, 1}) * n).view({-1});
  const torch::Tensor neighbours = cloud.reshape({-1, 3}).index_select(0, flat).view({batch, n, k, 3});
  const torch::Tensor centre = cloud.unsqueeze(2).expand({batch, n, k, 3});
  // Edge feature [x_j - x_i ; x_i ; x_j x x_i]: 3 vector channels per edge, (3, B, N, k, 3).
  const torch::Tensor edge =
      torch::stack({neighbours - centre, centre, torch::cross(neighbours, centre, -1)}, /*dim=*/-1).permute({3, 0, 1, 2, 4});
  torch::Tensor f = pos->forward(edge.contiguous()).mean(3);  // (3, B, N, C)
  for (auto& block : blocks) {
    torch::Tensor pooled = f.mean(2, true);  // (3, B, 1, C)
    if (sizes.pooled_normalisation) pooled = pooled / (pooled.norm(2, 0, true).mean(-1, true) + 1e-6);
    pooled = pooled.expand_as(f);
    f = block->forward(torch::cat({f, pooled}, -1));
  }
  torch::Tensor z = VnLinear(out_W, f.mean(2)).permute({1, 2, 0}).contiguous();  // (B, K, 3)
  if (sizes.latent_normalisation) z = z / (z.norm(2, -1).mean(-1).view({batch, 1, 1}) + 1e-6);
  return z;
}

torch::Tensor NdfNetImpl::Decode(const torch::Tensor& latent, const torch::Tensor& queries, torch::Tensor* descriptor) {
  const int64_t q = queries.size(1);
  const torch::Tensor norm2 = (queries * queries).sum(-1, true);                 // (B, Q, 1)
  const torch::Tensor along = torch::matmul(queries, latent.transpose(1, 2));    // (B, Q, K)
  const torch::Tensor z = latent.permute({2, 0, 1});                             // (3, B, K)
  const torch::Tensor mixed = VnLinear(latent_M, z);                             // (3, B, K)
  const torch::Tensor invariant = (z * mixed).sum(0).unsqueeze(1).expand({-1, q, -1});
  const torch::Tensor x0 = torch::cat({norm2, along, invariant}, -1);
  const double slope = sizes.leaky_slope;
  auto act = [slope](const torch::Tensor& t) { return torch::leaky_relu(t, slope); };
  std::vector<torch::Tensor> parts{x0};
  torch::Tensor h = dec_in->forward(x0);
  parts.push_back(h);
  for (size_t b = 0; b < fc1.size(); ++b) {
    h = h + fc2[b]->forward(act(fc1[b]->forward(act(h))));
    parts.push_back(h);
  }
  if (descriptor) {
    const torch::Tensor all = torch::cat(parts, -1);
    *descriptor = all / all.norm(2, -1, true).clamp_min(1e-12);
  }
  return dec_out->forward(act(h)).squeeze(-1);
}

std::map<std::string, torch::Tensor> NdfNetImpl::NamedTensors() {
  std::map<std::string, torch::Tensor> t;
  t["enc.pos.W"] = pos->W;
  t["enc.pos.U"] = pos->U;
  for (size_t b = 0; b < blocks.size(); ++b) {
    t["enc.block" + std::to_string(b + 1) + ".W"] = blocks[b]->W;
    t["enc.block" + std::to_string(b + 1) + ".U"] = blocks[b]->U;
  }
  t["enc.out.W"] = out_W;
  t["dec.latent.M"] = latent_M;
  t["dec.in.W"] = dec_in->weight;
  t["dec.in.b"] = dec_in->bias;
  for (size_t b = 0; b < fc1.size(); ++b) {
    const std::string p = "dec.block" + std::to_string(b + 1);
    t[p + ".fc1.W"] = fc1[b]->weight;
    t[p + ".fc1.b"] = fc1[b]->bias;
    t[p + ".fc2.W"] = fc2[b]->weight;
    t[p + ".fc2.b"] = fc2[b]->bias;
  }
  t["dec.out.W"] = dec_out->weight;
  t["dec.out.b"] = dec_out->bias;
  return t;
}

}  // namespace roam::train
