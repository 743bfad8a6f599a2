#include "ndf/ndf_encoder.h"

#include <string>

#include "geometry/farthest_point_sampling.h"
#include "ndf/ndf_kernels.h"

namespace roam::ndf {
namespace {

constexpr int kMaxCloudPoints = 65536;  // k-NN is O(N²); beyond this a spatial index is needed

// The k nearest points to point i by (squared distance, index): `index`/`distance` end up
// sorted ascending. Candidates arrive in index order and an equal distance never displaces
// an earlier entry, which is the "ties by lower index" rule.
void FindNeighbours(const Eigen::Matrix<float, Eigen::Dynamic, 3>& points, int n, int i, int k, float* scratch, int* index,
                    float* distance) {
  const float* px = points.col(0).data();
  const float* py = points.col(1).data();
  const float* pz = points.col(2).data();
  const float xi = px[i], yi = py[i], zi = pz[i];
  for (int j = 0; j < n; ++j) {  // vectorised: the bulk of the work
    const float dx = px[j] - xi, dy = py[j] - yi, dz = pz[j] - zi;
    scratch[j] = dx * dx + dy * dy + dz * dz;
  }
  int count = 0;
  for (int j = 0; j < n; ++j) {
    const float d = scratch[j];
    if (count == k && !(d < distance[k - 1])) continue;  // the common case once the list is full
    int slot = count < k ? count++ : k - 1;
    while (slot > 0 && distance[slot - 1] > d) {
      distance[slot] = distance[slot - 1];
      index[slot] = index[slot - 1];
      --slot;
    }
    distance[slot] = d;
    index[slot] = j;
  }
}

// Mean over points of a C × 3N feature block -> C × 3.
void PoolPoints(const Eigen::MatrixXf& features, int n, Eigen::MatrixXf* pooled) {
  pooled->setZero();
  for (int i = 0; i < n; ++i) *pooled += features.middleCols(3 * i, 3);
  *pooled /= static_cast<float>(n);
}

// Divides a set of 3-vectors (one per row) by their mean norm: a rotation-invariant scale,
// so the direction pattern is kept and the size no longer depends on how nearly the mean of
// nearly linear per-point features cancels (docs/ndf.md §4).
template <typename Rows>
void DivideByMeanNorm(Rows& vectors) {
  const float mean = vectors.rowwise().norm().mean();
  vectors /= mean + 1e-6f;
}

}  // namespace

Status NdfEncodeWorkspace::Prepare(const NdfConfig& config, int max_points) {
  ROAM_RETURN_IF_ERROR(config.Validate());
  if (max_points < config.knn_k || max_points > kMaxCloudPoints) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NDF encode workspace: max_points = " + std::to_string(max_points) + " is outside [knn_k, " +
                                                          std::to_string(kMaxCloudPoints) + "]");
  }
  const int C = config.channels;
  config_ = config;
  capacity_ = max_points;
  subset_.assign(static_cast<size_t>(max_points), 0);
  subset_points_.assign(static_cast<size_t>(max_points), math::Vec3::Zero());
  subset_distance_.assign(static_cast<size_t>(max_points), 0.0f);
  points_.setZero(max_points, 3);
  distance_.setZero(max_points);
  neighbours_.assign(static_cast<size_t>(config.knn_k), 0);
  neighbour_distance_.assign(static_cast<size_t>(config.knn_k), 0.0f);
  pos_weights_.setZero(C, 6);
  features_.setZero(C, 3 * max_points);
  next_.setZero(C, 3 * max_points);
  q_.setZero(C, 3 * max_points);
  dir_.setZero(C, 3 * max_points);
  pooled_.setZero(C, 3);
  pooled_q_.setZero(C, 3);
  pooled_dir_.setZero(C, 3);
  mixed_.setZero(config.latent, 3);
  return Status::Ok();
}

Status NdfEncodeJob::Validate() const {
  if (model == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: model is null");
  if (workspace == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: workspace is null");
  if (latent == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: latent is null");
  if (!model->weights.HasShapes(model->config)) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: the model's weights do not match its config (NdfModel::Validate says why)");
  }
  if (workspace->capacity() == 0 || !(workspace->config() == model->config)) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: workspace is not prepared for this model's config");
  }
  if (cloud.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: the point cloud is empty");
  if (cloud.size() < static_cast<size_t>(model->config.knn_k)) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NdfEncodeJob: the cloud has " + std::to_string(cloud.size()) + " points, fewer than knn_k = " +
                                                          std::to_string(model->config.knn_k));
  }
  if (cloud.size() > static_cast<size_t>(workspace->capacity())) {
    return Status::Error(ROAM_ERROR_BUFFER_TOO_SMALL, "NdfEncodeJob: the cloud has " + std::to_string(cloud.size()) +
                                                          " points, the workspace holds " + std::to_string(workspace->capacity()));
  }
  return Status::Ok();
}

Status NdfEncodeJob::Run() const {
  ROAM_RETURN_IF_ERROR(Validate());
  const NdfConfig& config = model->config;
  const NdfWeights& w = model->weights;
  NdfEncodeWorkspace& ws = *workspace;
  Normalisation norm;
  ROAM_RETURN_IF_ERROR(ComputeNormalisation(cloud, &norm));  // rejects NaN and degenerate clouds before sampling
  const std::span<const math::Vec3> encoded = EncodedPoints(config, cloud, ws.subset_, ws.subset_distance_, ws.subset_points_);
  if (encoded.size() != cloud.size()) ROAM_RETURN_IF_ERROR(ComputeNormalisation(encoded, &norm));
  const int n = static_cast<int>(encoded.size());
  const int k = config.knn_k, C = config.channels, K = config.latent;
  const float alpha = config.leaky_slope;
  for (int i = 0; i < n; ++i) ws.points_.row(i) = norm.Apply(encoded[i]).transpose();

  // 1–2. Edge layer, fused: for each edge j of point i, Q = W_pos E_ij and Dir = U_pos E_ij
  // channel by channel, VN-LeakyReLU, mean over the k edges. E_ij is never stored.
  ws.pos_weights_.leftCols(3) = w.enc_pos_W;
  ws.pos_weights_.rightCols(3) = w.enc_pos_U;
  const float* w0 = ws.pos_weights_.col(0).data();
  const float* w1 = ws.pos_weights_.col(1).data();
  const float* w2 = ws.pos_weights_.col(2).data();
  const float* u0 = ws.pos_weights_.col(3).data();
  const float* u1 = ws.pos_weights_.col(4).data();
  const float* u2 = ws.pos_weights_.col(5).data();
  float* qx = ws.q_.col(0).data();  // C-float scratch columns for one edge
  float* qy = ws.q_.col(1).data();
  float* qz = ws.q_.col(2).data();
  float* dx = ws.dir_.col(0).data();
  float* dy = ws.dir_.col(1).data();
  float* dz = ws.dir_.col(2).data();
  float* ox = ws.next_.col(0).data();
  float* oy = ws.next_.col(1).data();
  float* oz = ws.next_.col(2).data();
  for (int i = 0; i < n; ++i) {
    FindNeighbours(ws.points_, n, i, k, ws.distance_.data(), ws.neighbours_.data(), ws.neighbour_distance_.data());
    const math::Vec3 xi = ws.points_.row(i).transpose();
    auto sum = ws.features_.middleCols(3 * i, 3);
    sum.setZero();
    for (int e = 0; e < k; ++e) {
      const math::Vec3 xj = ws.points_.row(ws.neighbours_[e]).transpose();
      const math::Vec3 edge = xj - xi;  // channel 0; channel 1 is x_i, channel 2 x_j × x_i
      const math::Vec3 cross = xj.cross(xi);
      for (int o = 0; o < C; ++o) {
        qx[o] = w0[o] * edge.x() + w1[o] * xi.x() + w2[o] * cross.x();
        qy[o] = w0[o] * edge.y() + w1[o] * xi.y() + w2[o] * cross.y();
        qz[o] = w0[o] * edge.z() + w1[o] * xi.z() + w2[o] * cross.z();
        dx[o] = u0[o] * edge.x() + u1[o] * xi.x() + u2[o] * cross.x();
        dy[o] = u0[o] * edge.y() + u1[o] * xi.y() + u2[o] * cross.y();
        dz[o] = u0[o] * edge.z() + u1[o] * xi.z() + u2[o] * cross.z();
      }
      internal::VnLeakyReluChannels(qx, qy, qz, dx, dy, dz, C, alpha, ox, oy, oz);
      sum.col(0) += ws.next_.col(0);
      sum.col(1) += ws.next_.col(1);
      sum.col(2) += ws.next_.col(2);
    }
    sum /= static_cast<float>(k);
  }

  // 3. Blocks: F^b_i = VNLLR(W_b, U_b)([F^{b-1}_i ; G]), G the mean feature. The G half of
  // W_b·[F_i; G] is the same for every point: computed once (C × 3) and added per point.
  const int columns = 3 * n;
  for (const NdfEncoderBlockWeights& block : w.enc_blocks) {
    PoolPoints(ws.features_, n, &ws.pooled_);
    if (config.pooled_normalisation) DivideByMeanNorm(ws.pooled_);
    internal::Product(ws.pooled_q_, block.W.rightCols(C), ws.pooled_);
    internal::Product(ws.pooled_dir_, block.U.rightCols(C), ws.pooled_);
    internal::Product(ws.q_.leftCols(columns), block.W.leftCols(C), ws.features_.leftCols(columns));
    internal::Product(ws.dir_.leftCols(columns), block.U.leftCols(C), ws.features_.leftCols(columns));
    for (int i = 0; i < n; ++i) {
      ws.q_.middleCols(3 * i, 3) += ws.pooled_q_;
      ws.dir_.middleCols(3 * i, 3) += ws.pooled_dir_;
      internal::VnLeakyReluChannels(&ws.q_(0, 3 * i), &ws.q_(0, 3 * i + 1), &ws.q_(0, 3 * i + 2), &ws.dir_(0, 3 * i),
                                    &ws.dir_(0, 3 * i + 1), &ws.dir_(0, 3 * i + 2), C, alpha, &ws.next_(0, 3 * i),
                                    &ws.next_(0, 3 * i + 1), &ws.next_(0, 3 * i + 2));
    }
    ws.features_.swap(ws.next_);  // pointer swap, no copy or allocation
  }

  // 4. z = W_out · mean_i F_i, then everything about the latent the decoder needs per query.
  PoolPoints(ws.features_, n, &ws.pooled_);
  ObjectLatent& out = *latent;
  out.norm = norm;
  out.z.resize(K, 3);
  internal::Product(out.z, w.enc_out_W, ws.pooled_);
  if (config.latent_normalisation) DivideByMeanNorm(out.z);
  internal::Product(ws.mixed_, w.dec_latent_M, out.z);  // (M z)_a = Σ_b M_ab z_b
  out.invariants.resize(K);
  for (int a = 0; a < K; ++a) out.invariants[a] = out.z.row(a).dot(ws.mixed_.row(a));
  out.input_linear.resize(config.hidden, 4);
  internal::Product(out.input_linear.leftCols(3), w.dec_in_W.middleCols(1, K), out.z);
  out.input_linear.col(3) = w.dec_in_W.col(0);
  out.input_bias.resize(config.hidden);
  out.input_bias.noalias() = w.dec_in_W.middleCols(1 + K, K) * out.invariants;
  out.input_bias += w.dec_in_b;
  return Status::Ok();
}

std::span<const math::Vec3> EncodedPoints(const NdfConfig& config, std::span<const math::Vec3> cloud, std::span<int> indices,
                                          std::span<float> scratch, std::span<math::Vec3> subset) {
  if (config.encode_points <= 0 || cloud.size() <= static_cast<size_t>(config.encode_points)) return cloud;
  const int m = FarthestPointSample(cloud, config.encode_points, indices, scratch);
  for (int i = 0; i < m; ++i) subset[i] = cloud[indices[i]];
  return subset.first(static_cast<size_t>(m));
}

Status EncodeCloud(const NdfModel& model, std::span<const math::Vec3> cloud, ObjectLatent* latent) {
  NdfEncodeWorkspace workspace;
  // Capped so an oversized cloud gets Prepare's message; a small or empty one the job's.
  const int points = static_cast<int>(std::min<size_t>(cloud.size(), kMaxCloudPoints + 1));
  ROAM_RETURN_IF_ERROR(workspace.Prepare(model.config, std::max(points, model.config.knn_k)));
  NdfEncodeJob job;
  job.model = &model;
  job.cloud = cloud;
  job.workspace = &workspace;
  job.latent = latent;
  return job.Run();
}

}  // namespace roam::ndf
