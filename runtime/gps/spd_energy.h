// The goal-pose energy of one candidate pose on the target object and its gradient
// (paper §3.1 "Goal Pose Optimisation"): the weighted mean L1 distance between the SPD of the pose
// on the target and the reference SPD (E_d), plus the floor-penetration term E_f. Analytic
// gradients: NDF reverse pass -> SPD query fold -> PoseGradientJob -> rotation vectors.
// Angle limits E_a and the canonical-pose regulariser E_r join in the next step (issue 4).
#pragma once
#include <array>
#include <span>
#include <vector>

#include "gps/pose_priors.h"
#include "gps/seat_region.h"
#include "gps/spd_queries.h"
#include "ndf/ndf.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::gps {

inline constexpr int kSpdGroupCount = kCanonicalJointCount + kSpdLimbCount;
inline constexpr float kPlantedFootHeight = 0.05f;

// The lowest sole point of a foot (toe base, or ankle − ankle height): which joint and its height.
int SoleJoint(std::span<const math::Vec3> positions, int foot_side);  // 0 left, 1 right
// Pelvis forward, (left hip − right hip) × up, horizontal and normalised (+Z if degenerate):
// the facing E_o, the solver's start pruning and the goal-pose judge all measure.
math::Vec3 PelvisForward(std::span<const math::Vec3> positions);
// The vertical part of the hips→neck direction (1 upright, 0 lying): what E_u bounds.
float TorsoUp(std::span<const math::Vec3> positions);

// A canonical-skeleton pose as the optimiser sees it: world root translation and one local
// rotation vector per joint (q_j = Exp(θ_j); joint 0's is the root orientation).
struct SpdPose {
  math::Vec3 root_translation = math::Vec3::Zero();
  std::array<math::Vec3, kCanonicalJointCount> rotations;

  // Zero rotations explicitly: Eigen vectors are not zeroed by value-initialisation.
  SpdPose() { rotations.fill(math::Vec3::Zero()); }

  static SpdPose FromLocal(const math::Vec3& root_translation, std::span<const math::Quat> local_rotations);
};

// FK of a pose into caller arrays (one entry per canonical joint): local and world rotations,
// world positions. No allocation.
void SpdPoseForwardKinematics(const SpdPose& pose, std::span<math::Quat> local, std::span<math::Quat> world,
                              std::span<math::Vec3> positions);
// World joint positions of a pose.
std::array<math::Vec3, kCanonicalJointCount> SpdPoseJointPositions(const SpdPose& pose);
// The pose as a one-frame clip on the canonical skeleton (for the glTF exporter).
Clip SpdPoseClip(const SpdPose& pose);

struct SpdWeights {
  std::array<float, kSpdGroupCount> group;  // ω per joint / limb-midpoint group
  float floor = 0.0f;                       // λ_f
  float floor_height = 0.0f;                // G_y, metres
  float angle_limits = 0.0f;                // λ_a (needs SpdPriors::limits)
  float pose_prior = 0.0f;                  // λ_r (needs SpdPriors::canonical_reference)
  float clearance = 0.0f;                   // λ_c: body capsules reaching an obstacle point
  float body_scale = 1.0f;                  // × the canonical body's capsule radii (spd_energy.cpp)
  float foot_contact = 0.0f;                // λ_k: soles kept at the reference's height above the floor
  float footprint = 0.0f;                   // λ_t: hips kept over the obstacle's horizontal footprint
  float support = 0.0f;                     // λ_s: hips kept over the sitting surface (needs a SeatRegion)
  float facing = 0.0f;                      // λ_o: pelvis facing away from the backrest (SeatRegion::front)
  float upright = 0.0f;                     // λ_u: torso no more tilted than the reference's (SpdPriors::torso_up_min)
  SpdWeights() { group.fill(1.0f); }
};

struct SpdTerms {
  float descriptor = 0.0f;  // E_d
  float floor = 0.0f;       // λ_f E_f
  float angle = 0.0f;       // λ_a E_a
  float prior = 0.0f;       // λ_r E_r
  float clearance = 0.0f;   // λ_c E_c (beyond the paper: body capsules against the object's points)
  float foot = 0.0f;        // λ_k E_k (beyond the paper: planted feet stay planted)
  float footprint = 0.0f;   // λ_t E_t (beyond the paper: one sits or lies on the object, not beside it)
  float support = 0.0f;     // λ_s E_s (beyond the paper: ... and on a surface, not in front of it)
  float facing = 0.0f;      // λ_o E_o (beyond the paper: ... facing away from its backrest)
  float upright = 0.0f;     // λ_u E_u (beyond the paper: ... sitting up, not folded over)
  float Total() const { return descriptor + floor + angle + prior + clearance + foot + footprint + support + facing + upright; }
};

// What E_a and E_r compare against: the joint limits and the reference pose's canonical joint
// positions (CanonicalJointPositions of the reference pose, metres).
struct SpdPriors {
  JointLimits limits;
  std::array<math::Vec3, kCanonicalJointCount> canonical_reference;
  // Per foot (left, right): the reference sole's height above the floor when that foot is
  // planted (≤ kPlantedFootHeight), else a negative value and E_k ignores the foot.
  std::array<float, 2> planted_sole_height{-1.0f, -1.0f};
  // Whether the pose faces the seat's front (a sitting pose; E_o applies), or not (lying).
  bool faces_front = false;
  // E_u's bound: the least vertical part of the hips→neck direction (−1: no bound).
  float torso_up_min = -1.0f;
  SpdPriors() { canonical_reference.fill(math::Vec3::Zero()); }
};

// Descriptors of `queries` placed on `pose` over an encoded object: the reference SPD when
// the object is the reference object. D floats per query, query-major.
Status ComputeSpdDescriptors(const ndf::NdfModel& model, const ndf::ObjectLatent& object, std::span<const SpdQuery> queries,
                             const SpdPose& pose, std::vector<float>* descriptors);

// Holds the buffers of one optimisation: Prepare once (allocates), then Evaluate per
// iteration allocates nothing. The model, latent, queries and reference must outlive it.
// Not thread-safe; one per worker.
class SpdEnergy {
 public:
  // `priors` may be null when the weights never switch E_a / E_r on; `obstacle` (the target's
  // points, world metres) may be empty when λ_c, λ_t stay 0; `seat` may be null when λ_s
  // stays 0 (E_s is then 0). All are borrowed, not copied.
  Status Prepare(const ndf::NdfModel* model, const ndf::ObjectLatent* target, std::span<const SpdQuery> queries,
                 std::span<const float> reference, const SpdPriors* priors = nullptr,
                 std::span<const math::Vec3> obstacle = {}, const SeatRegion* seat = nullptr);
  // Energy terms at `pose`; `gradient` (optional) receives dE/d(root translation) and
  // dE/dθ_j. ROAM_ERROR_INVALID_ARGUMENT before Prepare, for a non-finite pose, or for
  // λ_a / λ_r > 0 without priors.
  Status Evaluate(const SpdPose& pose, const SpdWeights& weights, SpdTerms* terms, SpdPose* gradient);

 private:
  const ndf::NdfModel* model_ = nullptr;
  const ndf::ObjectLatent* target_ = nullptr;
  std::span<const SpdQuery> queries_;
  std::span<const float> reference_;
  const SpdPriors* priors_ = nullptr;
  std::span<const math::Vec3> obstacle_;
  const SeatRegion* seat_ = nullptr;
  std::vector<math::Vec3> near_obstacle_;  // E_c's scratch: the obstacle points near the body
  math::Vec3 footprint_centre_ = math::Vec3::Zero();  // of the obstacle, horizontal
  float footprint_radius_ = 0.0f;                     // largest horizontal distance from it
  ndf::NdfQueryWorkspace workspace_;
  std::array<math::Quat, kCanonicalJointCount> local_{}, world_{};
  std::array<math::Vec3, kCanonicalJointCount> positions_{}, position_gradients_{}, moments_{}, tangent_{};
  std::array<math::Vec3, 2 * kCanonicalJointCount> scratch_{};
  // E_r's second FK on the root-less pose.
  std::array<math::Quat, kCanonicalJointCount> canonical_local_{}, canonical_world_{};
  std::array<math::Vec3, kCanonicalJointCount> canonical_positions_{}, canonical_gradients_{}, canonical_tangent_{};
  std::array<math::Vec3, kCanonicalJointCount> scratch_limits_{};
  std::vector<math::Vec3> query_positions_, query_gradients_;
  std::vector<float> query_weights_;
};

}  // namespace roam::gps
