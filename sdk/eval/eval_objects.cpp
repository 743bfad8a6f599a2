#include "eval/eval_objects.h"

#include <chrono>

namespace roam::sdk {

Status PrepareEvalObject(const ndf::NdfModel& model, NamedSeat seat, std::string source, const math::Vec3& front, EvalObject* out) {
  out->seat = std::move(seat);
  out->source = std::move(source);
  ROAM_RETURN_IF_ERROR(SampleSeatCloud(out->seat, &out->cloud));
  ROAM_RETURN_IF_ERROR(ndf::EncodeCloud(model, out->cloud.points, &out->latent));
  ROAM_RETURN_IF_ERROR(ObjectFrameOf(out->cloud.points, &out->frame));
  out->has_backrest = HasBackrest(out->seat.category, out->seat.mesh, 0.0f);
  return GoalPoseJudge::Create(out->seat.mesh, front, 0.0f, &out->judge);  // the floor at y = 0
}

std::vector<Ablation> PaperAblations() {
  std::vector<Ablation> out;
  const gps::GoalOptions full = gps::DefaultGoalOptions();
  out.push_back({"full", "the service's settings: three stages, E_a and E_r, joint + limb-midpoint queries, 8 yaw starts", full, {}});

  // "All stages" (paper Fig. 6a): every degree of freedom and every term from the first
  // iteration, for as many iterations as the three stages have together.
  Ablation joint{"joint_optimisation", "one stage: root and articulation together, every term from the start", full, {}};
  gps::SpdStage all = full.schedule.stages.back();
  all.iterations = 0;
  for (const gps::SpdStage& s : full.schedule.stages) all.iterations += s.iterations;
  all.root_only = false;
  all.translation_scale = 1.0f;
  joint.options.schedule.stages = {all};
  out.push_back(joint);

  auto without = [&](const char* name, const char* description, bool angle, bool prior) {
    Ablation a{name, description, full, {}};
    for (gps::SpdStage& s : a.options.schedule.stages) {
      if (angle) s.weights.angle_limits = 0.0f;
      if (prior) s.weights.pose_prior = 0.0f;
    }
    out.push_back(a);
  };
  without("no_Ea", "without the angle-limit term E_a", true, false);
  without("no_Er", "without the pose regulariser E_r", false, true);
  without("no_Ea_Er", "without E_a and E_r", true, true);

  Ablation joints{"joint_sampling", "queries around the joints only (no limb midpoints)", full, {}};
  joints.queries.limb_midpoints = false;
  out.push_back(joints);
  Ablation perturbed{"perturbed_sampling", "joint + midpoint queries, each group's centre moved by N(0, 0.05) NDF units", full, {}};
  perturbed.queries.centre_jitter = 0.05f;
  out.push_back(perturbed);

  for (int k : {1, 2, 4}) {
    Ablation a{"yaw_starts_" + std::to_string(k), std::to_string(k) + " yaw start" + (k == 1 ? "" : "s") + " instead of 8", full, {}};
    a.options.yaw_starts = k;
    out.push_back(a);
  }
  return out;
}

Status SolveAndJudge(const ndf::NdfModel& model, std::span<const gps::PreparedReference> prepared, const EvalObject& object,
                     const std::string& action, const gps::GoalOptions& options, gps::SpdEnergy* energy, GoalSample* out) {
  const std::vector<const gps::PreparedReference*> candidates = PickReferences(prepared, object.seat.category, action, false);
  if (candidates.empty()) return Status::Error(ROAM_ERROR_UNSUPPORTED, "SolveAndJudge: no reference pair for action " + action);
  const auto start = std::chrono::steady_clock::now();
  ROAM_RETURN_IF_ERROR(gps::SolveGoalPose(model, candidates, object.latent, object.cloud.points, options, energy, &out->result));
  out->solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out->reference = candidates[out->result.chosen_reference];
  out->metrics = object.judge->Measure(out->result.pose);
  out->plausible = IsPlausibleGoal(out->metrics, object.has_backrest);
  const auto joints = gps::SpdPoseJointPositions(out->result.pose);
  return SimulateGoalPose(object.seat.mesh, joints, PhysicsOptions{}, &out->physics);
}

}  // namespace roam::sdk
