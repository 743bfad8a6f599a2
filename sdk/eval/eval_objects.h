// The objects and solver variants roam-eval measures (docs/results.md): each test object
// made ready once (cloud, NDF latent, frame, judge), the ablated solver settings of the
// paper's §4.4 and supplementary, and one goal pose solved and judged on one object.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "eval/physics_stability.h"
#include "eval/shape_change.h"
#include "gps/goal_solver.h"
#include "ndf/ndf_encoder.h"
#include "seats/goal_metrics.h"
#include "seats/seat_sets.h"

namespace roam::sdk {

struct EvalObject {
  NamedSeat seat;
  std::string source;  // "procedural" (test-split seeds, never trained on) or "shared"
  PointCloud cloud;    // SampleSeatCloud
  ndf::ObjectLatent latent;
  ObjectFrame frame;
  bool has_backrest = true;
  std::unique_ptr<GoalPoseJudge> judge;
};
// `front`: the seat's front in the world, for the judge (the seats come facing +Z).
Status PrepareEvalObject(const ndf::NdfModel& model, NamedSeat seat, std::string source, const math::Vec3& front, EvalObject* out);

// One solver variant. Variants with other query options need their own prepared pairs.
struct Ablation {
  std::string name;         // "full", "joint_optimisation", ...
  std::string description;
  gps::GoalOptions options;
  gps::SpdQueryOptions queries;
};
// "full" (the service's settings) first, then: all stages at once, without E_a, without E_r,
// without both, joint-only and perturbed query sampling, and 1, 2 and 4 yaw starts.
std::vector<Ablation> PaperAblations();

struct GoalSample {
  gps::GoalResult result;
  const gps::PreparedReference* reference = nullptr;  // the pair the solver chose
  GoalPoseMetrics metrics;
  PhysicsResult physics;
  bool plausible = false;
  double solve_ms = 0.0;
};
// Solves `object` with the pairs of `action` that suit it, then judges and simulates the pose.
Status SolveAndJudge(const ndf::NdfModel& model, std::span<const gps::PreparedReference> prepared, const EvalObject& object,
                     const std::string& action, const gps::GoalOptions& options, gps::SpdEnergy* energy, GoalSample* out);

}  // namespace roam::sdk
