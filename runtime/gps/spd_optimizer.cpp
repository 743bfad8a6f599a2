#include "gps/spd_optimizer.h"

#include <cmath>
#include <limits>

namespace roam::gps {
namespace {

constexpr int kParameterCount = 3 + 3 * kCanonicalJointCount;

void ToVector(const SpdPose& pose, std::span<float> out) {
  for (int a = 0; a < 3; ++a) out[a] = pose.root_translation[a];
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    for (int a = 0; a < 3; ++a) out[3 + 3 * j + a] = pose.rotations[j][a];
  }
}

void FromVector(std::span<const float> in, SpdPose* pose) {
  for (int a = 0; a < 3; ++a) pose->root_translation[a] = in[a];
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    for (int a = 0; a < 3; ++a) pose->rotations[j][a] = in[3 + 3 * j + a];
  }
}

}  // namespace

SpdOptimizerOptions PaperSpdSchedule() {
  SpdOptimizerOptions o;
  SpdStage root;
  root.iterations = 250;
  root.root_only = true;
  root.weights.group[kLeftLeg] = root.weights.group[kRightLeg] = 3.0f;  // the knees
  SpdStage all;
  all.iterations = 100;
  SpdStage regularised;
  regularised.iterations = 150;
  regularised.weights.floor = kDefaultFloorWeight;
  regularised.weights.angle_limits = kDefaultAngleLimitWeight;
  regularised.weights.pose_prior = kDefaultPosePriorWeight;
  o.stages = {root, all, regularised};
  return o;
}

Status OptimizeSpdPose(SpdEnergy& energy, const SpdPose& start, const SpdOptimizerOptions& options, SpdResult* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "OptimizeSpdPose: out is null");
  if (options.stages.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "OptimizeSpdPose: no stages");
  for (const SpdStage& s : options.stages) {
    if (s.iterations < 0) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "OptimizeSpdPose: a stage has a negative iteration count");
  }
  if (!std::isfinite(options.translation_rate) || !std::isfinite(options.rotation_rate) || options.translation_rate < 0 ||
      options.rotation_rate < 0) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "OptimizeSpdPose: step sizes must be finite and >= 0");
  }
  std::vector<float> params(kParameterCount), gradient_vector(kParameterCount), rates(kParameterCount);
  ToVector(start, params);
  SpdPose pose = start, gradient, best = start;
  SpdTerms terms;
  Adam adam;
  out->stage_energy.clear();
  out->iterations = 0;
  for (const SpdStage& stage : options.stages) {
    for (int i = 0; i < kParameterCount; ++i) {
      const bool moves = !stage.root_only || i < 6;  // translation + joint 0's rotation vector
      rates[i] = moves ? (i < 3 ? options.translation_rate * stage.translation_scale : options.rotation_rate) : 0.0f;
    }
    adam.Reset(kParameterCount);  // a fresh optimiser per stage: the energy changes between stages
    float best_energy = std::numeric_limits<float>::infinity();
    float window_start_energy = best_energy;  // best energy `patience` iterations ago
    for (int it = 0; it <= stage.iterations; ++it) {
      if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) {
        return Status::Error(ROAM_ERROR_CANCELLED, "goal pose optimisation cancelled");
      }
      FromVector(params, &pose);
      bool last = it == stage.iterations;  // evaluate the final pose, no step after it
      ROAM_RETURN_IF_ERROR(energy.Evaluate(pose, stage.weights, &terms, last ? nullptr : &gradient));
      if (!std::isfinite(terms.Total())) return Status::Error(ROAM_ERROR_INTERNAL, "goal pose energy is not finite");
      if (terms.Total() < best_energy) best_energy = terms.Total(), best = pose;
      if (stage.patience > 0 && it > 0 && it % stage.patience == 0) {
        if (window_start_energy - best_energy <= stage.tolerance * std::abs(best_energy)) last = true;
        window_start_energy = best_energy;
      }
      if (last) break;
      ToVector(gradient, gradient_vector);
      adam.Step(params, gradient_vector, rates);
      ++out->iterations;
    }
    out->stage_energy.push_back(best_energy);
    ToVector(best, params);  // the next stage starts from this stage's best pose
  }
  out->pose = best;
  return Status::Ok();
}

}  // namespace roam::gps
