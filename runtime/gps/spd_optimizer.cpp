#include "gps/spd_optimizer.h"

#include <cmath>
#include <limits>

#include "math/rotation.h"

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
  std::vector<float> params(kParameterCount), gradient_vector(kParameterCount), rates(kParameterCount), scaled_rates(kParameterCount);
  // Adam step sizes that do not depend on the object's yaw: the horizontal translation shares
  // one second moment (x and z are turned into each other by a yaw).
  std::vector<int> groups(kParameterCount);
  for (int i = 0; i < kParameterCount; ++i) groups[i] = i;
  groups[2] = 0;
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
    adam.ShareSecondMoments(groups);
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
      // The root turns in its own frame, q0 <- q0 · Exp(δ): the gradient in δ at 0 is
      // Jr(θ0)^-T ∂E/∂θ0 (math::RightJacobian). Adam's moments then do not depend on
      // which way the object faces in the world.
      const math::Vec3 theta0(params[3], params[4], params[5]);
      const math::Vec3 body = math::RightJacobian(theta0).transpose().inverse() * gradient.rotations[0];
      for (int a = 0; a < 3; ++a) params[3 + a] = 0.0f, gradient_vector[3 + a] = body[a];
      // Step sizes fall from 1× to 0.1× over the stage (cosine), so a stage settles into its
      // minimum instead of circling it at the full step: placements of one seat that differ by
      // rounding then end in the same minimum.
      const float fall = 0.55f + 0.45f * std::cos(3.14159265f * static_cast<float>(it) / static_cast<float>(std::max(stage.iterations, 1)));
      for (int i = 0; i < kParameterCount; ++i) scaled_rates[i] = rates[i] * fall;
      adam.Step(params, gradient_vector, scaled_rates);
      const math::Vec3 delta(params[3], params[4], params[5]);
      const math::Vec3 turned = math::RotationVectorFromQuat(math::QuatFromRotationVector(theta0) * math::QuatFromRotationVector(delta));
      for (int a = 0; a < 3; ++a) params[3 + a] = turned[a];
      ++out->iterations;
    }
    out->stage_energy.push_back(best_energy);
    ToVector(best, params);  // the next stage starts from this stage's best pose
  }
  out->pose = best;
  return Status::Ok();
}

}  // namespace roam::gps
