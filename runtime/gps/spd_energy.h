// The goal-pose energy of one candidate pose on the target object and its gradient
// (paper §3.1 "Goal Pose Optimisation"): the weighted L1 distance between the SPD of the pose
// on the target and the reference SPD (E_d), plus the floor-penetration term E_f. Analytic
// gradients: NDF reverse pass -> SPD query fold -> PoseGradientJob -> rotation vectors.
// Angle limits E_a and the canonical-pose regulariser E_r join in the next step (issue 4).
#pragma once
#include <array>
#include <span>
#include <vector>

#include "gps/spd_queries.h"
#include "ndf/ndf.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::gps {

inline constexpr int kSpdGroupCount = kCanonicalJointCount + kSpdLimbCount;

// A canonical-skeleton pose as the optimiser sees it: world root translation and one local
// rotation vector per joint (q_j = Exp(θ_j); joint 0's is the root orientation).
struct SpdPose {
  math::Vec3 root_translation = math::Vec3::Zero();
  std::array<math::Vec3, kCanonicalJointCount> rotations;

  // Zero rotations explicitly: Eigen vectors are not zeroed by value-initialisation.
  SpdPose() { rotations.fill(math::Vec3::Zero()); }

  static SpdPose FromLocal(const math::Vec3& root_translation, std::span<const math::Quat> local_rotations);
};

struct SpdWeights {
  std::array<float, kSpdGroupCount> group;  // ω per joint / limb-midpoint group
  float floor = 0.0f;                       // λ_f
  float floor_height = 0.0f;                // G_y, metres
  SpdWeights() { group.fill(1.0f); }
};

struct SpdTerms {
  float descriptor = 0.0f;  // E_d
  float floor = 0.0f;       // λ_f E_f
  float Total() const { return descriptor + floor; }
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
  Status Prepare(const ndf::NdfModel* model, const ndf::ObjectLatent* target, std::span<const SpdQuery> queries,
                 std::span<const float> reference);
  // Energy terms at `pose`; `gradient` (optional) receives dE/d(root translation) and
  // dE/dθ_j. ROAM_ERROR_INVALID_ARGUMENT before Prepare or for a non-finite pose.
  Status Evaluate(const SpdPose& pose, const SpdWeights& weights, SpdTerms* terms, SpdPose* gradient);

 private:
  const ndf::NdfModel* model_ = nullptr;
  const ndf::ObjectLatent* target_ = nullptr;
  std::span<const SpdQuery> queries_;
  std::span<const float> reference_;
  ndf::NdfQueryWorkspace workspace_;
  std::array<math::Quat, kCanonicalJointCount> local_{}, world_{};
  std::array<math::Vec3, kCanonicalJointCount> positions_{}, position_gradients_{}, moments_{}, tangent_{};
  std::array<math::Vec3, 2 * kCanonicalJointCount> scratch_{};
  std::vector<math::Vec3> query_positions_, query_gradients_;
  std::vector<float> query_weights_;
};

}  // namespace roam::gps
