#include "lnsm/lnsm_model.h"

#include <cmath>

#include "bundle/bundle_io.h"
#include "lnsm/lnsm_features.h"

namespace roam::lnsm {
namespace {

Status Bad(const std::string& what) { return Status::Error(ROAM_ERROR_PARSE, "lnsm model: " + what); }

}  // namespace

Status LnsmConfig::Validate() const {
  if (frame_input != kFrameInputSize || goal_input != kGoalInputSize || gating_input != kGatingInputSize ||
      output != kOutputSize)
    return Bad("feature sizes " + std::to_string(frame_input) + "/" + std::to_string(goal_input) + "/" +
               std::to_string(gating_input) + "/" + std::to_string(output) + " differ from this build's " +
               std::to_string(kFrameInputSize) + "/" + std::to_string(kGoalInputSize) + "/" +
               std::to_string(kGatingInputSize) + "/" + std::to_string(kOutputSize));
  auto ok = [](int v) { return v > 0 && v <= 4096; };
  if (!ok(encoder_hidden) || !ok(gating_hidden) || !ok(expert_hidden) || experts < 1 || experts > 64)
    return Bad("hidden sizes must be in 1..4096 and experts in 1..64");
  return Status::Ok();
}

std::vector<TensorSpec> LnsmTensorSpecs(const LnsmConfig& c) {
  const int H = c.encoder_hidden, G = c.gating_hidden, E = c.experts, X = c.expert_hidden;
  return {
      {"norm.frame.mean", {c.frame_input}},   {"norm.frame.std", {c.frame_input}},
      {"norm.goal.mean", {c.goal_input}},     {"norm.goal.std", {c.goal_input}},
      {"norm.gating.mean", {c.gating_input}}, {"norm.gating.std", {c.gating_input}},
      {"norm.output.mean", {c.output}},       {"norm.output.std", {c.output}},
      {"frame.fc1.W", {H, c.frame_input}},    {"frame.fc1.b", {H}},
      {"frame.fc2.W", {H, H}},                {"frame.fc2.b", {H}},
      {"goal.fc1.W", {H, c.goal_input}},      {"goal.fc1.b", {H}},
      {"goal.fc2.W", {H, H}},                 {"goal.fc2.b", {H}},
      {"gating.fc1.W", {G, c.gating_input}},  {"gating.fc1.b", {G}},
      {"gating.fc2.W", {G, G}},               {"gating.fc2.b", {G}},
      {"gating.fc3.W", {E, G}},               {"gating.fc3.b", {E}},
      {"experts.fc1.W", {E, X, 2 * H}},       {"experts.fc1.b", {E, X}},
      {"experts.fc2.W", {E, X, X}},           {"experts.fc2.b", {E, X}},
      {"experts.fc3.W", {E, c.output, X}},    {"experts.fc3.b", {E, c.output}},
  };
}

int LnsmModel::ParameterCount() const {
  int n = 0;
  for (const Dense* d : {&frame1, &frame2, &goal1, &goal2, &gate1, &gate2, &gate3}) n += d->W.size() + d->b.size();
  for (const ExpertLayer* e : {&expert1, &expert2, &expert3}) n += e->W.size() + e->b.size();
  return n;
}

int64_t LnsmModel::MultiplyAddsPerStep() const {
  int64_t n = 0;
  for (const Dense* d : {&frame1, &frame2, &goal1, &goal2, &gate1, &gate2, &gate3}) n += d->W.size();
  for (const ExpertLayer* e : {&expert1, &expert2, &expert3}) n += e->W.size() + e->b.size();  // + blending
  return n;
}

Status LoadLnsmModel(const bundle::ModelData& data, LnsmModel* out) {
  LnsmModel m;
  LnsmConfig& c = m.config;
  const bundle::Config& cfg = data.config;
  ROAM_RETURN_IF_ERROR(cfg.GetInt("frame_input", &c.frame_input));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("goal_input", &c.goal_input));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("gating_input", &c.gating_input));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("output", &c.output));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("encoder_hidden", &c.encoder_hidden));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("gating_hidden", &c.gating_hidden));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("experts", &c.experts));
  ROAM_RETURN_IF_ERROR(cfg.GetInt("expert_hidden", &c.expert_hidden));
  ROAM_RETURN_IF_ERROR(c.Validate());
  auto get = [&](const TensorSpec& spec, const bundle::TensorData** t) -> Status {
    ROAM_RETURN_IF_ERROR(data.GetTensor(spec.name, spec.shape, t));
    for (float v : (*t)->data)
      if (!std::isfinite(v)) return Bad("tensor " + spec.name + " holds a non-finite value");
    return Status::Ok();
  };
  for (const TensorSpec& spec : LnsmTensorSpecs(c)) {
    const bundle::TensorData* t = nullptr;
    ROAM_RETURN_IF_ERROR(get(spec, &t));
    const float* v = t->data.data();
    const std::string& n = spec.name;
    auto vec = [&](Eigen::VectorXf* dst) { *dst = Eigen::Map<const Eigen::VectorXf>(v, t->data.size()); };
    auto mat = [&](RowMatrixXf* dst, int rows, int cols) { *dst = Eigen::Map<const RowMatrixXf>(v, rows, cols); };
    const int rows = spec.shape[0], cols = spec.shape.size() > 1 ? spec.shape[1] : 1;
    if (n.rfind("norm.", 0) == 0) {
      Eigen::VectorXf* dst = n == "norm.frame.mean" ? &m.frame_mean : n == "norm.frame.std" ? &m.frame_std
                           : n == "norm.goal.mean" ? &m.goal_mean : n == "norm.goal.std" ? &m.goal_std
                           : n == "norm.gating.mean" ? &m.gating_mean : n == "norm.gating.std" ? &m.gating_std
                           : n == "norm.output.mean" ? &m.output_mean : &m.output_std;
      vec(dst);
      if (n.ends_with(".std") && (dst->array() <= 0.0f).any()) return Bad("tensor " + n + " has a non-positive entry");
    } else if (n.rfind("experts.", 0) == 0) {
      ExpertLayer* e = n.starts_with("experts.fc1") ? &m.expert1 : n.starts_with("experts.fc2") ? &m.expert2 : &m.expert3;
      if (n.ends_with(".W")) {
        e->out = spec.shape[1];
        mat(&e->W, spec.shape[0] * spec.shape[1], spec.shape[2]);
      } else {
        mat(&e->b, rows, cols);
      }
    } else {
      Dense* d = n.starts_with("frame.fc1") ? &m.frame1 : n.starts_with("frame.fc2") ? &m.frame2
               : n.starts_with("goal.fc1") ? &m.goal1 : n.starts_with("goal.fc2") ? &m.goal2
               : n.starts_with("gating.fc1") ? &m.gate1 : n.starts_with("gating.fc2") ? &m.gate2 : &m.gate3;
      if (n.ends_with(".W")) mat(&d->W, rows, cols);
      else vec(&d->b);
    }
  }
  const bundle::TensorData* in = data.FindTensor("parity.inputs");
  const bundle::TensorData* outs = data.FindTensor("parity.outputs");
  if (in && outs) {
    const int width = c.frame_input + c.goal_input + c.gating_input;
    if (in->shape.size() != 2 || outs->shape.size() != 2 || in->shape[1] != width || outs->shape[1] != c.output ||
        in->shape[0] != outs->shape[0] || static_cast<int64_t>(in->data.size()) != in->ElementCount() ||
        static_cast<int64_t>(outs->data.size()) != outs->ElementCount())
      return Bad("parity tensors have the wrong shape");
    m.parity_inputs = Eigen::Map<const RowMatrixXf>(in->data.data(), in->shape[0], width);
    m.parity_outputs = Eigen::Map<const RowMatrixXf>(outs->data.data(), outs->shape[0], c.output);
  }
  *out = std::move(m);
  return Status::Ok();
}

Status LoadLnsmModelFile(const std::string& bundle_path, LnsmModel* out) {
  bundle::ModelBundle bundle;
  ROAM_RETURN_IF_ERROR(bundle::ReadBundleFile(bundle_path, &bundle));
  const bundle::ModelData* data = nullptr;
  ROAM_RETURN_IF_ERROR(bundle.GetModelByKind("lnsm", &data));
  return LoadLnsmModel(*data, out);
}

}  // namespace roam::lnsm
