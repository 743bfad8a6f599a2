// NDF encoder Φ (docs/ndf.md §4): a point cloud in world metres becomes the object latent
// the decoder reads. Runs once per object; buffers come from a workspace sized at set-up.
#pragma once
#include <Eigen/Core>

#include <span>
#include <vector>

#include "common/status.h"
#include "math/types.h"
#include "ndf/ndf_weights.h"
#include "ndf/normalisation.h"

namespace roam::ndf {

// Everything the decoder needs about one object, computed once by the encoder. Tied to the
// model that encoded it: decoding with other weights gives garbage.
struct ObjectLatent {
  Normalisation norm;  // world -> normalised frame: q' = (q - c) / s
  // z ∈ ℝ^{K×3}, row a = z_a, in the normalised frame.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> z;
  Eigen::VectorXf invariants;  // K: ⟨z_a, (M z)_a⟩, the latent-only third of x₀
  // A_in split so a query costs H×4 instead of H×(1+2K): h₀ = input_linear · [q'; ‖q'‖²] + input_bias,
  // input_linear = [A_in[:, 1..K] · z | A_in[:, 0]] (H × 4), input_bias = A_in[:, K+1..2K] · invariants + a_in.
  Eigen::Matrix<float, Eigen::Dynamic, 4> input_linear;
  Eigen::VectorXf input_bias;

  // Sizes match `config` (true after a successful encode with a model of that config).
  bool Matches(const NdfConfig& config) const {
    return z.rows() == config.latent && invariants.size() == config.latent && input_linear.rows() == config.hidden &&
           input_bias.size() == config.hidden;
  }
};

// Scratch for NdfEncodeJob, allocated by Prepare for clouds of up to `max_points`.
class NdfEncodeWorkspace {
 public:
  Status Prepare(const NdfConfig& config, int max_points);
  int capacity() const { return capacity_; }
  const NdfConfig& config() const { return config_; }

 private:
  friend struct NdfEncodeJob;
  NdfConfig config_;
  int capacity_ = 0;
  std::vector<int> subset_;                         // farthest-point subset (config.encode_points)
  std::vector<math::Vec3> subset_points_;
  std::vector<float> subset_distance_;
  Eigen::Matrix<float, Eigen::Dynamic, 3> points_;  // normalised cloud, one contiguous column per axis
  Eigen::VectorXf distance_;                        // squared distances from one point to all
  std::vector<int> neighbours_;                     // k nearest of one point
  std::vector<float> neighbour_distance_;
  Eigen::Matrix<float, Eigen::Dynamic, 6> pos_weights_;  // columns W_pos(:,0..2), U_pos(:,0..2)
  // Vector features, C × 3N: columns 3i..3i+2 are point i's C 3-vectors (x, y, z).
  Eigen::MatrixXf features_, next_, q_, dir_;
  Eigen::MatrixXf pooled_, pooled_q_, pooled_dir_, mixed_;  // C × 3 / K × 3
};

// Encodes one cloud. Validate: model, workspace (prepared for model->config) and latent set;
// 1 <= knn_k <= cloud size <= workspace capacity. A cloud larger than config.encode_points
// (when set) is reduced to that many points by farthest-point sampling first, and the
// normalisation is that of the encoded points. Run additionally fails with
// ROAM_ERROR_INVALID_ARGUMENT for NaN/infinite points or a cloud whose points all coincide.
// k-NN is brute force (O(N²), fine to a few thousand points), in the normalised frame, ordered
// by (squared distance, index): the point itself is always a candidate at distance 0.
// No allocation once `latent` has been sized by an earlier run with the same config.
struct NdfEncodeJob {
  const NdfModel* model = nullptr;
  std::span<const math::Vec3> cloud;  // world metres
  NdfEncodeWorkspace* workspace = nullptr;
  ObjectLatent* latent = nullptr;     // output

  Status Validate() const;
  Status Run() const;
};

// The points the encoder reads (docs/ndf.md §4 step 0): `cloud` itself, or — when
// config.encode_points is set and the cloud is larger — its farthest-point subset, written
// into `subset`. `indices` and `scratch` hold cloud.size() entries, `subset` at least
// encode_points. No allocation. The trainer's parity vectors use it to encode what Run does.
std::span<const math::Vec3> EncodedPoints(const NdfConfig& config, std::span<const math::Vec3> cloud, std::span<int> indices,
                                          std::span<float> scratch, std::span<math::Vec3> subset);

// One-off convenience: prepares a workspace for this cloud and runs the job (allocates).
Status EncodeCloud(const NdfModel& model, std::span<const math::Vec3> cloud, ObjectLatent* latent);

}  // namespace roam::ndf
