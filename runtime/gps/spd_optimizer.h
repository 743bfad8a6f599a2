// Staged Adam minimisation of the SPD energy (supplementary "SPD Optimisation"): stage 1
// moves only the root (translation and orientation) with heavier knee descriptors, stage 2
// all degrees of freedom, stage 3 all with the regularisers. Deterministic: no randomness.
#pragma once
#include <atomic>
#include <vector>

#include "gps/adam.h"
#include "gps/spd_energy.h"

namespace roam::gps {

struct SpdStage {
  int iterations = 0;
  bool root_only = false;  // only the root translation and joint 0's rotation move
  float translation_scale = 1.0f;  // this stage's translation step = translation_rate × this
  SpdWeights weights;
  // Early stop: the stage ends once its best energy has improved by less than
  // `tolerance` × |best| over the last `patience` iterations. patience 0: never.
  int patience = 0;
  float tolerance = 1e-4f;
};

struct SpdOptimizerOptions {
  std::vector<SpdStage> stages;
  // Adam step sizes. The paper's 1 for translation is in its own units; in metres that
  // would jump a metre per step, so ours is 1 cm (docs/gps.md). Rotations: the paper's 0.01 rad.
  float translation_rate = 0.01f;
  float rotation_rate = 0.01f;
  // Checked every iteration; once true the run ends with ROAM_ERROR_CANCELLED. May be null.
  const std::atomic<bool>* cancel = nullptr;
};

// The paper's schedule: 250 root-only iterations with knee weight 3, 100 with all DoF, 150
// with the regularisers (λ_r, λ_a, λ_f), floor at y = 0. The λ values are ours, not the
// paper's: its E_d is scaled differently (docs/gps.md "Weights").
SpdOptimizerOptions PaperSpdSchedule();

// Final-stage regulariser weights for our E_d (a weighted mean over queries of per-query L1
// distances of L2-normalised descriptors; positions in metres, angles in radians).
// docs/gps.md "Weights" says how they were chosen.
inline constexpr float kDefaultFloorWeight = 1000.0f;
inline constexpr float kDefaultAngleLimitWeight = 100.0f;
inline constexpr float kDefaultPosePriorWeight = 10.0f;
inline constexpr float kDefaultClearanceWeight = 100.0f;
inline constexpr float kDefaultFootContactWeight = 1000.0f;
inline constexpr float kDefaultFootprintWeight = 1000.0f;
inline constexpr float kDefaultSupportWeight = 10000.0f;
inline constexpr float kDefaultFacingWeight = 100.0f;
inline constexpr float kDefaultUprightWeight = 1000.0f;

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
