// Staged Adam minimisation of the SPD energy (supplementary "SPD Optimisation"): stage 1
// moves only the root (translation and orientation) with heavier knee descriptors, stage 2
// all degrees of freedom, stage 3 all with the regularisers. Deterministic: no randomness.
#pragma once
#include <vector>

#include "gps/adam.h"
#include "gps/spd_energy.h"

namespace roam::gps {

struct SpdStage {
  int iterations = 0;
  bool root_only = false;  // only the root translation and joint 0's rotation move
  SpdWeights weights;
};

struct SpdOptimizerOptions {
  std::vector<SpdStage> stages;
  // Adam step sizes. The paper's 1 for translation is in its own units; in metres that
  // would jump a metre per step, so ours is 1 cm (docs/gps.md). Rotations: the paper's 0.01 rad.
  float translation_rate = 0.01f;
  float rotation_rate = 0.01f;
};

// The paper's schedule: 250 root-only iterations with knee weight 3, 100 with all DoF, 150
// with the floor term (λ_f; E_a and E_r are not implemented yet), floor at y = 0.
SpdOptimizerOptions PaperSpdSchedule();

struct SpdResult {
  SpdPose pose;                     // the lowest-energy pose seen in the last stage
  std::vector<float> stage_energy;  // total energy at the end of each stage
  int iterations = 0;
};

// Minimises from `start`. `energy` must be prepared for the target object. The result
// holds the best pose of the final stage. ROAM_ERROR_INVALID_ARGUMENT for no stages, a
// negative iteration count or non-finite rates; errors of SpdEnergy::Evaluate pass through.
Status OptimizeSpdPose(SpdEnergy& energy, const SpdPose& start, const SpdOptimizerOptions& options, SpdResult* out);

}  // namespace roam::gps
