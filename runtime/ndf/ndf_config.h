// Sizes of the object descriptor field (docs/ndf.md §2). The bundle's model config stores
// them under the keys named below; trainer and runtime must agree on every field.
#pragma once
#include "common/status.h"

namespace roam::ndf {

struct NdfConfig {
  int knn_k = 16;            // `knn_k`: neighbours per point in the edge feature, self included
  int channels = 32;         // `channels`: encoder vector channels C
  int encoder_blocks = 3;    // `encoder_blocks`: B_e
  int latent = 64;           // `latent`: K latent 3-vectors
  int hidden = 128;          // `hidden`: decoder width H
  int decoder_blocks = 5;    // `decoder_blocks`: B_d
  float leaky_slope = 0.2f;  // `leaky_slope`: α of the VN and decoder leaky ReLUs
  // `pooled_normalisation` / `latent_normalisation` (0 or 1, absent = 0; docs/ndf.md §4):
  // divide the pooled block input G, and the latent z, by their mean vector norm.
  bool pooled_normalisation = false;
  bool latent_normalisation = false;
  // `encode_points` (absent = 0): a larger cloud is first reduced to this many points by
  // farthest-point sampling (docs/ndf.md §4); 0 encodes every point.
  int encode_points = 0;

  // x₀ = [‖q'‖² ; ⟨q', z_a⟩ ; ⟨z_a, (Mz)_a⟩]
  int InputDim() const { return 1 + 2 * latent; }
  // D = (1 + 2K) + (B_d + 1)·H; 897 for the defaults.
  int DescriptorDim() const { return InputDim() + (decoder_blocks + 1) * hidden; }

  // ROAM_ERROR_INVALID_ARGUMENT naming the first field out of range. α must lie in [0, 1]:
  // the runtime evaluates leaky-ReLU as max(x, αx).
  Status Validate() const;

  bool operator==(const NdfConfig&) const = default;
};

}  // namespace roam::ndf
