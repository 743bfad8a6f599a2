#include "gps/goal_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "math/rotation.h"
#include "ndf/ndf_encoder.h"

namespace roam::gps {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kTorsoLean = 0.1f;  // E_u's slack on the reference torso's vertical cosine

// The reference pose turned by `yaw` about +Y, its hips put at snap + R·hip_offset.
SpdPose StartPose(const PreparedReference& reference, const math::Vec3& snap, float yaw) {
  const math::Quat turn(Eigen::AngleAxisf(yaw, math::Vec3::UnitY()));
  SpdPose pose = reference.source.pose;
  pose.rotations[0] = math::RotationVectorFromQuat(turn * math::QuatFromRotationVector(pose.rotations[0]));
  pose.root_translation = snap + turn * reference.hip_offset;
  return pose;
}

}  // namespace

Status PrepareReference(const ndf::NdfModel& model, const GoalReference& reference, const JointLimits& limits,
                        const SpdQueryOptions& query_options, PreparedReference* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "PrepareReference: out is null");
  if (reference.cloud.size() < 64) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "PrepareReference: the reference cloud has < 64 points");
  ndf::ObjectLatent latent;
  ROAM_RETURN_IF_ERROR(ndf::EncodeCloud(model, reference.cloud, &latent));
  PreparedReference prepared;
  prepared.source = reference;
  ROAM_RETURN_IF_ERROR(BuildSpdQueries(CanonicalSkeleton(), query_options, latent.norm.scale, &prepared.queries));
  ROAM_RETURN_IF_ERROR(ComputeSpdDescriptors(model, latent, prepared.queries, reference.pose, &prepared.descriptors));
  prepared.priors.limits = limits;
  CanonicalJointPositions(reference.pose.rotations, prepared.priors.canonical_reference);
  SeatRegion seat;
  ROAM_RETURN_IF_ERROR(BuildSeatRegion(reference.cloud, &seat));
  const std::array<math::Vec3, kCanonicalJointCount> positions = SpdPoseJointPositions(reference.pose);
  for (int side = 0; side < 2; ++side) {
    const int joint = SoleJoint(positions, side);
    const float sole = positions[joint].y() - (joint == kLeftFoot || joint == kRightFoot ? kCanonicalAnkleHeight : 0.0f) - seat.floor;
    prepared.priors.planted_sole_height[side] = sole <= kPlantedFootHeight ? std::max(sole, 0.0f) : -1.0f;
  }
  prepared.priors.faces_front = reference.action == GoalAction::kSit;
  // E_u: the torso may lean up to ~0.1 (in the cosine) further than the reference's.
  prepared.priors.torso_up_min = TorsoUp(positions) - kTorsoLean;
  prepared.hip_offset = reference.pose.root_translation - seat.snap;
  prepared.principal_yaw = seat.yaw;
  *out = std::move(prepared);
  return Status::Ok();
}

GoalOptions DefaultGoalOptions() {
  GoalOptions options;
  std::vector<SpdStage>& stages = options.schedule.stages;  // the paper's three, then ours on top
  stages[0].iterations = 150;  // the paper's 250 gave the same poses (docs/gps.md "Speed")
  for (size_t i = 0; i < stages.size(); ++i) {
    SpdWeights& w = stages[i].weights;
    stages[i].patience = 10;
    w.floor = kDefaultFloorWeight;
    w.clearance = kDefaultClearanceWeight;
    w.foot_contact = kDefaultFootContactWeight;
    w.footprint = kDefaultFootprintWeight;
    w.support = kDefaultSupportWeight;
    w.facing = kDefaultFacingWeight;
    w.upright = kDefaultUprightWeight;
    if (i > 0) {
      // After the root stage the body stays where it was placed; only the limbs adapt,
      // under the priors (without them the descriptor term drags the hips off the seat).
      stages[i].translation_scale = 0.0f;
      w.angle_limits = kDefaultAngleLimitWeight;
      w.pose_prior = kDefaultPosePriorWeight;
    }
  }
  return options;
}

Status SolveGoalPose(const ndf::NdfModel& model, std::span<const PreparedReference* const> references, const ndf::ObjectLatent& target,
                     std::span<const math::Vec3> target_cloud, const GoalOptions& options, SpdEnergy* energy, GoalResult* out) {
  if (energy == nullptr || out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: energy or out is null");
  if (references.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: no reference pair");
  for (const PreparedReference* r : references) {
    if (r == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: a reference pair is null");
  }
  if (options.schedule.stages.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: no stages");
  if (options.yaw_starts < 1 || options.yaw_starts > 64) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: yaw_starts must be 1..64");
  if (target_cloud.size() < 64) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SolveGoalPose: the target cloud has < 64 points");
  SeatRegion seat;
  ROAM_RETURN_IF_ERROR(BuildSeatRegion(target_cloud, &seat));
  const math::Vec3 snap = seat.snap;
  const float target_yaw = seat.yaw;
  const float floor = seat.floor;  // the object stands on the floor of E_f and E_k

  GoalOptions floored = options;
  for (SpdStage& stage : floored.schedule.stages) stage.weights.floor_height = floor;
  SpdOptimizerOptions first = floored.schedule;
  first.cancel = options.cancel;
  first.stages.resize(1);
  const int root_iterations = first.stages[0].iterations;
  first.stages[0].iterations = std::min(root_iterations, std::max(options.screen_iterations, 0));

  // Screen every (pair, yaw start) trial, in parallel when asked; each trial is independent.
  const int starts = options.yaw_starts;
  const int trial_count = static_cast<int>(references.size()) * starts;
  std::vector<SpdResult> trials(trial_count);
  std::vector<Status> statuses(trial_count);
  auto yaw_of = [&](int t) {
    const PreparedReference& ref = *references[t / starts];
    return target_yaw - ref.principal_yaw + 2.0f * kPi * static_cast<float>(t % starts) / static_cast<float>(starts);
  };
  // A sitting start that faces the backrest (more than 90° off the seat's front) would only
  // lose to E_o: it is not screened, which halves the trials on seats with a backrest.
  auto faces_away = [&](int t) {
    const PreparedReference& ref = *references[t / starts];
    if (!seat.has_front || !ref.priors.faces_front) return false;
    return PelvisForward(SpdPoseJointPositions(StartPose(ref, snap, yaw_of(t)))).dot(seat.front) < 0.0f;
  };
  auto screen = [&](SpdEnergy* e, int first_trial, int step) {
    int prepared_for = -1;  // Prepare allocates: once per pair, not per trial
    for (int t = first_trial; t < trial_count; t += step) {
      const int r = t / starts;
      const PreparedReference& ref = *references[r];
      if (faces_away(t)) {
        trials[t].stage_energy.assign(1, std::numeric_limits<float>::infinity());
        continue;
      }
      statuses[t] = r == prepared_for ? Status::Ok() : e->Prepare(&model, &target, ref.queries, ref.descriptors, &ref.priors, target_cloud, &seat);
      if (statuses[t].ok()) prepared_for = r, statuses[t] = OptimizeSpdPose(*e, StartPose(ref, snap, yaw_of(t)), first, &trials[t]);
    }
  };
  const int threads = std::clamp(options.threads, 1, trial_count);
  if (threads == 1) {
    screen(energy, 0, 1);
  } else {
    std::vector<SpdEnergy> helpers(threads - 1);
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back([&, t] { screen(&helpers[t - 1], t, threads); });
    screen(energy, 0, threads);
    for (std::thread& t : pool) t.join();
  }
  GoalResult result;
  std::vector<int> order(trial_count);
  for (int t = 0; t < trial_count; ++t) {
    ROAM_RETURN_IF_ERROR(statuses[t]);
    result.iterations += trials[t].iterations;
    order[t] = t;
  }
  // The best screened trials (ties: the lower index) finish the schedule; the lowest final
  // energy wins.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return trials[a].stage_energy.back() < trials[b].stage_energy.back(); });
  const int finalists = std::clamp(options.finalists, 1, trial_count);
  float best_energy = std::numeric_limits<float>::infinity();
  for (int f = 0; f < finalists; ++f) {
    const int t = order[f];
    const PreparedReference& reference = *references[t / starts];
    ROAM_RETURN_IF_ERROR(energy->Prepare(&model, &target, reference.queries, reference.descriptors, &reference.priors, target_cloud, &seat));
    SpdOptimizerOptions rest = floored.schedule;
    rest.cancel = options.cancel;
    rest.stages[0].iterations = root_iterations - first.stages[0].iterations;
    SpdResult refined;
    ROAM_RETURN_IF_ERROR(OptimizeSpdPose(*energy, trials[t].pose, rest, &refined));
    result.iterations += refined.iterations;
    if (refined.stage_energy.back() < best_energy) {
      best_energy = refined.stage_energy.back();
      result.chosen_reference = t / starts;
      result.chosen_start = t % starts;
      result.start_yaw = yaw_of(t);
      result.stage_energy = refined.stage_energy;
      result.pose = refined.pose;
    }
  }
  result.energy = result.stage_energy.back();
  *out = std::move(result);
  return Status::Ok();
}

Status SolveGoalPose(const ndf::NdfModel& model, const PreparedReference& reference, const ndf::ObjectLatent& target,
                     std::span<const math::Vec3> target_cloud, const GoalOptions& options, SpdEnergy* energy, GoalResult* out) {
  const PreparedReference* one[] = {&reference};
  return SolveGoalPose(model, one, target, target_cloud, options, energy, out);
}

}  // namespace roam::gps
