// One l-NSM step for one or many characters, in Eigen (docs/lnsm.md §4): normalise, frame
// and goal encoders, gating network, the gate-blended experts, denormalise. Jobs in the ozz
// style: the caller owns a workspace sized once for the most characters it will step, and
// Run() never allocates. A model is read-only and may be shared between threads; a workspace
// is used by one thread at a time.
#pragma once
#include <span>

#include "common/status.h"
#include "lnsm/lnsm_model.h"

namespace roam::lnsm {

// Scratch for up to `Capacity()` characters (characters are columns).
class LnsmWorkspace {
 public:
  Status Allocate(const LnsmModel& model, int max_characters);
  int Capacity() const { return capacity_; }

 private:
  friend struct LnsmStepJob;
  int capacity_ = 0;
  const LnsmModel* model_ = nullptr;
  Eigen::MatrixXf frame_, goal_, gating_, frame_h_, goal_h_, gate_h1_, gate_h2_, gate_, z_, all_, x1_, x2_, y_;
};

// Inputs and outputs are row-major, one row per character: count x kFrameInputSize, ...
struct LnsmStepJob {
  const LnsmModel* model = nullptr;
  LnsmWorkspace* workspace = nullptr;  // allocated for this model, Capacity() >= count
  int count = 1;
  std::span<const float> frame_inputs;   // raw features (lnsm_features.h), not normalised
  std::span<const float> goal_inputs;
  std::span<const float> gating_inputs;
  std::span<float> outputs;              // count x kOutputSize, denormalised
  std::span<float> expert_weights;       // optional: count x experts, the gate's blend
  bool Validate() const;
  bool Run() const;
};

// Inputs of many characters as row-major matrices (one row per character), for tools, tests
// and benchmarks that hold them that way.
struct LnsmInputRows {
  RowMatrixXf frame, goal, gating;
  // From rows of frame | goal | gating concatenated (the layout of the parity tensors).
  static LnsmInputRows Split(const RowMatrixXf& concatenated);
  // A job over all rows, writing `outputs` (resized to rows x kOutputSize).
  LnsmStepJob Job(const LnsmModel& model, LnsmWorkspace* workspace, RowMatrixXf* outputs) const;
};

}  // namespace roam::lnsm
