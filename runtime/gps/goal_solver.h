// One goal pose: a reference pair transferred onto a target object (paper §3.1, DESIGN.md §2).
// Beyond the paper: the start is tried at several yaws about the target (chosen by energy
// after the root stage), so a seat in any orientation works; stages stop early once the
// energy stops falling; the run can be cancelled between iterations.
//
// Equivariance: every choice is tied to the object, not to the world frame. The start
// position is the seat region's snap point, the start yaws come from the cloud's principal
// horizontal axis, FPS and the NDF are rigid-motion invariant, and the optimiser's steps do
// not depend on the world axes (spd_optimizer.cpp). So a yaw-rotated and translated seat
// gets the same pose, rotated and translated with it.
#pragma once
#include <atomic>
#include <span>
#include <vector>

#include "gps/goal_references.h"
#include "gps/seat_region.h"
#include "gps/spd_optimizer.h"
#include "ndf/ndf.h"

namespace roam::gps {

// A reference pair made ready for solving: its queries, its SPD on its own object, its
// priors and where it sits relative to the object's snap point. Immutable once built, so
// any number of solver threads can share one.
struct PreparedReference {
  GoalReference source;
  std::vector<SpdQuery> queries;
  std::vector<float> descriptors;  // ψ_ref, D per query
  SpdPriors priors;
  math::Vec3 hip_offset = math::Vec3::Zero();  // reference hips − reference snap point (world)
  float principal_yaw = 0.0f;                  // the reference cloud's principal horizontal axis
};

Status PrepareReference(const ndf::NdfModel& model, const GoalReference& reference, const JointLimits& limits,
                        const SpdQueryOptions& query_options, PreparedReference* out);

// Starting yaws tried by default: with 8 (every 45°), one start is within 22.5° of any
// seat's best orientation (4 left the Winchester armchair's thigh in its arm, docs/gps.md).
inline constexpr int kDefaultYawStarts = 8;

struct GoalOptions {
  SpdOptimizerOptions schedule = PaperSpdSchedule();  // stage 0 is run once per yaw start
  int yaw_starts = kDefaultYawStarts;  // evenly spaced about the principal axis; 1 = the principal axis only
  // Each start runs this many root-stage iterations; only the best start finishes the stage.
  int screen_iterations = 20;
  // How many of the best screened trials run the whole schedule (the lowest final energy wins).
  int finalists = 1;
  // Threads for the yaw-start screening (the caller's plus threads − 1 started per solve).
  // The result does not depend on it: every start is solved alone, ties go to the lower start.
  int threads = 1;
  const std::atomic<bool>* cancel = nullptr;
};

// The service's schedule: the paper's three stages with our extra terms and early stopping
// (docs/gps.md "Schedule").
GoalOptions DefaultGoalOptions();

struct GoalResult {
  SpdPose pose;
  std::vector<float> stage_energy;  // the chosen start's energy after each stage
  float energy = 0.0f;              // the final total energy
  int iterations = 0;               // over every start and stage
  int chosen_reference = 0;        // index into the candidate pairs
  int chosen_start = 0;
  float start_yaw = 0.0f;           // radians about +Y, relative to the reference pose
};

// Solves for `target` (encoded with `model`; `target_cloud` is the cloud it was encoded from,
// used for the snap point and principal axis). `energy` is the caller's per-thread
// workspace. ROAM_ERROR_CANCELLED when options.cancel becomes true.
Status SolveGoalPose(const ndf::NdfModel& model, const PreparedReference& reference, const ndf::ObjectLatent& target,
                     std::span<const math::Vec3> target_cloud, const GoalOptions& options, SpdEnergy* energy, GoalResult* out);
// The same over several candidate pairs (say a chair with and one without a backrest): every
// pair is screened at every yaw start, and the lowest screened energy picks the pair too.
Status SolveGoalPose(const ndf::NdfModel& model, std::span<const PreparedReference* const> references, const ndf::ObjectLatent& target,
                     std::span<const math::Vec3> target_cloud, const GoalOptions& options, SpdEnergy* energy, GoalResult* out);

}  // namespace roam::gps
