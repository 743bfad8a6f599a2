#include "lnsm/lnsm_network.h"

#include <cmath>

#include "lnsm/lnsm_features.h"
#include "math/piecewise_product.h"

namespace roam::lnsm {
namespace {

using Eigen::Index;
using Eigen::MatrixXf;

template <class M>
void Elu(M&& m) {
  for (Index c = 0; c < m.cols(); ++c) {
    float* v = &m.coeffRef(0, c);
    for (Index r = 0; r < m.rows(); ++r) v[r] = v[r] > 0.0f ? v[r] : std::expm1(v[r]);
  }
}

// out = act(W x + b) for the first `n` columns.
template <class Out, class In>
void DenseLayer(const Dense& d, const In& x, Out&& out, bool elu) {
  math::Product(out, d.W, x);
  out.colwise() += d.b;
  if (elu) Elu(out);
}

// Copies `n` raw rows (row-major, width = mean.size()) into the first n columns, normalised.
void Normalise(std::span<const float> raw, int n, const Eigen::VectorXf& mean, const Eigen::VectorXf& std,
               MatrixXf& dst) {
  const Index w = mean.size();
  for (int c = 0; c < n; ++c) {
    const Eigen::Map<const Eigen::VectorXf> x(raw.data() + c * w, w);
    dst.col(c) = (x - mean).cwiseQuotient(std);
  }
}

// out(:, c) = sum_e gate(e, c) * (all(e*O : e*O+O, c) + b(e, :)).
template <class Out>
void Blend(const ExpertLayer& layer, const MatrixXf& all, const MatrixXf& gate, int n, Out&& out) {
  const int O = layer.out, E = static_cast<int>(layer.b.rows());
  for (int c = 0; c < n; ++c) {
    auto o = out.col(c);
    o.setZero();
    for (int e = 0; e < E; ++e) o += gate(e, c) * (all.block(e * O, c, O, 1) + layer.b.row(e).transpose());
  }
}

}  // namespace

Status LnsmWorkspace::Allocate(const LnsmModel& m, int max_characters) {
  if (max_characters < 1) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "workspace needs room for 1 character or more");
  const LnsmConfig& c = m.config;
  const int n = max_characters, H = c.encoder_hidden, X = c.expert_hidden, E = c.experts;
  return CatchAsStatus("LnsmWorkspace::Allocate", ROAM_ERROR_OUT_OF_MEMORY, [&] {
    frame_.resize(c.frame_input, n);
    goal_.resize(c.goal_input, n);
    gating_.resize(c.gating_input, n);
    frame_h_.resize(H, n);
    goal_h_.resize(H, n);
    gate_h1_.resize(c.gating_hidden, n);
    gate_h2_.resize(c.gating_hidden, n);
    gate_.resize(E, n);
    z_.resize(2 * H, n);
    all_.resize(static_cast<Index>(E) * std::max(X, c.output), n);
    x1_.resize(X, n);
    x2_.resize(X, n);
    y_.resize(c.output, n);
    capacity_ = n;
    model_ = &m;
    return Status::Ok();
  });
}

bool LnsmStepJob::Validate() const {
  if (!model || !workspace || workspace->model_ != model || count < 1 || count > workspace->Capacity()) return false;
  const LnsmConfig& c = model->config;
  const size_t n = static_cast<size_t>(count);
  return frame_inputs.size() == n * c.frame_input && goal_inputs.size() == n * c.goal_input &&
         gating_inputs.size() == n * c.gating_input && outputs.size() == n * c.output &&
         (expert_weights.empty() || expert_weights.size() == n * c.experts);
}

bool LnsmStepJob::Run() const {
  if (!Validate()) return false;
  const LnsmModel& m = *model;
  LnsmWorkspace& w = *workspace;
  const int n = count, H = m.config.encoder_hidden, E = m.config.experts;
  Normalise(frame_inputs, n, m.frame_mean, m.frame_std, w.frame_);
  Normalise(goal_inputs, n, m.goal_mean, m.goal_std, w.goal_);
  Normalise(gating_inputs, n, m.gating_mean, m.gating_std, w.gating_);
  // Encoders: the frame encoder's output is the top half of z, the goal encoder's the bottom.
  DenseLayer(m.frame1, w.frame_.leftCols(n), w.frame_h_.leftCols(n), true);
  DenseLayer(m.frame2, w.frame_h_.leftCols(n), w.z_.topLeftCorner(H, n), true);
  DenseLayer(m.goal1, w.goal_.leftCols(n), w.goal_h_.leftCols(n), true);
  DenseLayer(m.goal2, w.goal_h_.leftCols(n), w.z_.bottomLeftCorner(H, n), true);
  // Gate: softmax over the experts.
  DenseLayer(m.gate1, w.gating_.leftCols(n), w.gate_h1_.leftCols(n), true);
  DenseLayer(m.gate2, w.gate_h1_.leftCols(n), w.gate_h2_.leftCols(n), true);
  DenseLayer(m.gate3, w.gate_h2_.leftCols(n), w.gate_.leftCols(n), false);
  for (int c = 0; c < n; ++c) {
    auto g = w.gate_.col(c);
    g.array() = (g.array() - g.maxCoeff()).exp();
    g /= g.sum();
  }
  // Experts: every expert's layer in one product, mixed by the gate (equal to blending the
  // weights first, since each layer is linear before its activation).
  const ExpertLayer* layers[3] = {&m.expert1, &m.expert2, &m.expert3};
  MatrixXf* inputs[3] = {&w.z_, &w.x1_, &w.x2_};
  for (int l = 0; l < 3; ++l) {
    const Index rows = static_cast<Index>(E) * layers[l]->out;
    math::Product(w.all_.topLeftCorner(rows, n), layers[l]->W, inputs[l]->leftCols(n));
    if (l < 2) {
      MatrixXf& next = l == 0 ? w.x1_ : w.x2_;
      Blend(*layers[l], w.all_, w.gate_, n, next.leftCols(n));
      Elu(next.leftCols(n));
    } else {
      Blend(*layers[l], w.all_, w.gate_, n, w.y_.leftCols(n));
    }
  }
  const int O = m.config.output;
  for (int c = 0; c < n; ++c) {
    Eigen::Map<Eigen::VectorXf> out(outputs.data() + static_cast<size_t>(c) * O, O);
    out = w.y_.col(c).cwiseProduct(m.output_std) + m.output_mean;
    if (!expert_weights.empty()) Eigen::Map<Eigen::VectorXf>(expert_weights.data() + static_cast<size_t>(c) * E, E) = w.gate_.col(c);
  }
  return true;
}

LnsmInputRows LnsmInputRows::Split(const RowMatrixXf& rows) {
  LnsmInputRows r;
  if (rows.cols() != kFrameInputSize + kGoalInputSize + kGatingInputSize) return r;
  r.frame = rows.leftCols(kFrameInputSize);
  r.goal = rows.middleCols(kFrameInputSize, kGoalInputSize);
  r.gating = rows.rightCols(kGatingInputSize);
  return r;
}

LnsmStepJob LnsmInputRows::Job(const LnsmModel& model, LnsmWorkspace* workspace, RowMatrixXf* outputs) const {
  outputs->resize(frame.rows(), kOutputSize);
  LnsmStepJob job;
  job.model = &model;
  job.workspace = workspace;
  job.count = static_cast<int>(frame.rows());
  job.frame_inputs = {frame.data(), static_cast<size_t>(frame.size())};
  job.goal_inputs = {goal.data(), static_cast<size_t>(goal.size())};
  job.gating_inputs = {gating.data(), static_cast<size_t>(gating.size())};
  job.outputs = {outputs->data(), static_cast<size_t>(outputs->size())};
  return job;
}

}  // namespace roam::lnsm
