#include "lnsm/lnsm_dataset.h"

#include "motiondb/clip_features.h"

namespace roam::train {
namespace {

std::pair<torch::Tensor, torch::Tensor> Stats(const torch::Tensor& x) {
  torch::Tensor mean = x.mean(0);
  torch::Tensor std = x.std(0, /*unbiased=*/false);
  std = torch::where(std < 1e-3, torch::ones_like(std), std);
  return {mean, std};
}

}  // namespace

LnsmSamples BuildSamples(const sdk::MotionDatabase& db, bool validation, float interaction_weight) {
  int64_t n = 0;
  for (const sdk::LabelledClip& c : db.clips)
    if (c.validation == validation) n += std::max(0, c.FrameCount() - 2);
  LnsmSamples s;
  s.frame = torch::empty({n, lnsm::kFrameInputSize});
  s.goal = torch::empty({n, lnsm::kGoalInputSize});
  s.gating = torch::empty({n, lnsm::kGatingInputSize});
  s.output = torch::empty({n, lnsm::kOutputSize});
  s.weight = torch::empty({n});
  s.clip_of.reserve(n);
  float* f = s.frame.data_ptr<float>();
  float* g = s.goal.data_ptr<float>();
  float* t = s.gating.data_ptr<float>();
  float* y = s.output.data_ptr<float>();
  float* w = s.weight.data_ptr<float>();
  int64_t i = 0;
  for (size_t ci = 0; ci < db.clips.size(); ++ci) {
    const sdk::LabelledClip& c = db.clips[ci];
    if (c.validation != validation) continue;
    for (int frame = 1; frame + 1 < c.FrameCount(); ++frame, ++i) {
      sdk::WriteClipSample(c, frame, {f + i * lnsm::kFrameInputSize, lnsm::kFrameInputSize},
                           {g + i * lnsm::kGoalInputSize, lnsm::kGoalInputSize},
                           {t + i * lnsm::kGatingInputSize, lnsm::kGatingInputSize},
                           {y + i * lnsm::kOutputSize, lnsm::kOutputSize});
      w[i] = c.goal_frame >= 0 ? interaction_weight : 1.0f;
      s.clip_of.push_back(static_cast<int>(ci));
    }
  }
  return s;
}

LnsmNormalisation ComputeNormalisation(const LnsmSamples& s) {
  LnsmNormalisation n;
  std::tie(n.frame_mean, n.frame_std) = Stats(s.frame);
  std::tie(n.goal_mean, n.goal_std) = Stats(s.goal);
  std::tie(n.gating_mean, n.gating_std) = Stats(s.gating);
  std::tie(n.output_mean, n.output_std) = Stats(s.output);
  return n;
}

void Normalise(const LnsmNormalisation& n, LnsmSamples* s) {
  s->frame.sub_(n.frame_mean).div_(n.frame_std);
  s->goal.sub_(n.goal_mean).div_(n.goal_std);
  s->gating.sub_(n.gating_mean).div_(n.gating_std);
  s->output.sub_(n.output_mean).div_(n.output_std);
}

}  // namespace roam::train
