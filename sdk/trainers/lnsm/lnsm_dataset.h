// The motion database as training tensors: every sample of every clip through
// sdk/motiondb/clip_features.h, split by clip into training and validation.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "lnsm/lnsm_net.h"
#include "motiondb/motion_database.h"

namespace roam::train {

struct LnsmSamples {
  torch::Tensor frame, goal, gating, output;  // raw features, [N, width]
  torch::Tensor weight;                       // [N] sampling weight
  std::vector<int> clip_of;                   // database clip index per sample
  int64_t Count() const { return frame.defined() ? frame.size(0) : 0; }
};

// Samples of the clips with validation == `validation`. Frames of interaction clips (a goal)
// get sampling weight `interaction_weight`, the rest 1.
LnsmSamples BuildSamples(const sdk::MotionDatabase& db, bool validation, float interaction_weight);

// Mean and std per feature of `s` (std below 1e-3 becomes 1: constant features pass through).
LnsmNormalisation ComputeNormalisation(const LnsmSamples& s);

// (x - mean) / std in place on all four tensors.
void Normalise(const LnsmNormalisation& n, LnsmSamples* s);

}  // namespace roam::train
