// Private to runtime/ndf: the inner loops the encoder, decoder and gradient share.
#pragma once
#include <Eigen/Core>

#include <algorithm>
#include <span>

#include "math/piecewise_product.h"
#include "math/types.h"
#include "ndf/ndf_decoder.h"

namespace roam::ndf::internal {

using math::PieceSize;
using math::Product;

// out = σ(x) = max(x, αx) (valid for α in [0, 1]), column by column.
template <class Out, class In>
void LeakyRelu(Out&& out, const In& x, float alpha) {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const float* in = &x.coeff(0, c);
    float* o = &out.coeffRef(0, c);
    for (Eigen::Index r = 0; r < x.rows(); ++r) o[r] = std::max(in[r], alpha * in[r]);
  }
}

// g ⊙= σ'(x): 1 where x > 0, α elsewhere (PyTorch's choice at 0).
template <class Grad, class In>
void MultiplyLeakyDerivative(Grad&& g, const In& x, float alpha) {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const float* in = &x.coeff(0, c);
    float* o = &g.coeffRef(0, c);
    for (Eigen::Index r = 0; r < x.rows(); ++r) o[r] = in[r] > 0.0f ? o[r] : alpha * o[r];
  }
}

// VN-LeakyReLU (docs/ndf.md §3) on features laid out C × 3M (item m = columns 3m..3m+2), from
// Q = W·V and Dir = U·V: out = α q + (1-α) r, r = q if ⟨q,d⟩ >= 0 else q - ⟨q,d⟩/(‖d‖²+ε) d.
// Written as out = q - (1-α)·[t<0]·t/(‖d‖²+ε)·d; `out` may be `q` itself.
inline constexpr float kVnEpsilon = 1e-6f;

inline void VnLeakyReluChannels(const float* qx, const float* qy, const float* qz, const float* dx, const float* dy, const float* dz,
                                int channels, float alpha, float* ox, float* oy, float* oz) {
  for (int o = 0; o < channels; ++o) {
    const float t = qx[o] * dx[o] + qy[o] * dy[o] + qz[o] * dz[o];
    const float dd = dx[o] * dx[o] + dy[o] * dy[o] + dz[o] * dz[o];
    const float f = t < 0.0f ? (1.0f - alpha) * t / (dd + kVnEpsilon) : 0.0f;
    ox[o] = qx[o] - f * dx[o];
    oy[o] = qy[o] - f * dy[o];
    oz[o] = qz[o] - f * dz[o];
  }
}

// The decoder's per-tile passes, shared by NdfEvaluateJob and NdfDescriptorGradientJob.
struct QueryKernels {
  // Forward for queries [begin, begin+count): fills features, pre-activations, inverse norms
  // and (if wanted) logits in the workspace.
  static void Forward(const NdfModel& model, const ObjectLatent& latent, std::span<const math::Vec3> queries, int begin, int count,
                      bool want_logits, NdfQueryWorkspace* ws);
  // ψ of those queries into `out` (query-major, D each, already offset to `begin`).
  static void WriteDescriptors(const NdfQueryWorkspace& ws, int begin, int count, float* out);
  // Loss and gradient of those queries after Forward; returns their share of E.
  static double Backward(const NdfModel& model, const ObjectLatent& latent, std::span<const float> reference,
                         std::span<const float> query_weights, int begin, int count, NdfQueryWorkspace* ws, std::span<math::Vec3> gradient);
  // Shared validation of model / latent / workspace / queries.
  static Status ValidateCommon(const NdfModel* model, const ObjectLatent* latent, const NdfQueryWorkspace* ws,
                               std::span<const math::Vec3> queries, const char* job);
};

}  // namespace roam::ndf::internal
