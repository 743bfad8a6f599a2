// The query points of the Skeletal Pose Descriptor (paper §3.1 and supplementary "SPD
// Optimisation"; DESIGN.md §2): Gaussian samples around every joint and the 8 limb
// midpoints, drawn once and attached rigidly to a joint so the same set serves the
// reference pose and every pose the optimisation tries.
#pragma once
#include <span>
#include <vector>

#include "common/status.h"
#include "motion/clip.h"

namespace roam::gps {

// One query point: joint `joint`'s world transform applied to `offset` (metres, the joint's
// local frame). `group` is the joint or limb midpoint it was sampled around: 0..J-1 the
// joints, J..J+7 the midpoints in kSpdLimbs order. The descriptor weights are per group.
struct SpdQuery {
  int joint = 0;
  math::Vec3 offset = math::Vec3::Zero();
  int group = 0;
};

// The limbs whose midpoints get their own group: thigh, shin, upper arm, forearm, left then
// right, as (proximal joint, distal joint) of the canonical skeleton.
inline constexpr int kSpdLimbCount = 8;

struct SpdQueryOptions {
  // 35 groups × 2 = 70 queries. DESIGN.md's 350 gave the same goal poses on 12 chairs at
  // 3.6× the time (docs/gps.md "Speed").
  int samples_per_group = 2;
  float sigma = 0.025f;        // standard deviation in NDF normalised units (paper: 0.025)
  uint64_t seed = 1;
  // The supplementary's query-sampling ablation (docs/results.md): false keeps only the
  // joint groups ("joint sampling"); the default adds the 8 limb midpoints ("bone sampling").
  bool limb_midpoints = true;
  // "Perturbation sampling": each group's samples are centred on its joint or midpoint moved
  // by one Gaussian offset of this standard deviation (NDF units), drawn once per group from
  // its own stream, so 0 leaves the default queries bit for bit as they were.
  float centre_jitter = 0.0f;
};

// Draws the query set for the canonical skeleton. `ndf_scale` converts the NDF's units to
// metres: the reference object's normalisation scale (docs/ndf.md §1), so σ means the same
// as in the paper. Offsets are drawn in each joint's local frame (an isotropic Gaussian is
// the same in any frame); a limb midpoint's samples are centred half-way along the bone.
// ROAM_ERROR_INVALID_ARGUMENT for a skeleton that is not the canonical one, a count < 1, or
// a non-finite or negative σ, jitter or scale. Deterministic for a given seed.
Status BuildSpdQueries(const Skeleton& skeleton, const SpdQueryOptions& options, float ndf_scale, std::vector<SpdQuery>* out);

// World positions of the queries for a pose (world rotations and positions from FK).
// Spans: one entry per joint, one output per query. No allocation.
void SpdQueryPositions(std::span<const SpdQuery> queries, std::span<const math::Quat> world_rotations,
                       std::span<const math::Vec3> world_positions, std::span<math::Vec3> out);

// Folds dE/dq of every query into the inputs of PoseGradientJob: adds each gradient to its
// joint's position gradient and its moment (q - p_joint) × dE/dq to attached_moments. Both
// outputs are accumulated into (zero them first). No allocation.
void FoldSpdQueryGradients(std::span<const SpdQuery> queries, std::span<const math::Vec3> query_positions,
                           std::span<const math::Vec3> world_positions, std::span<const math::Vec3> query_gradients,
                           std::span<math::Vec3> position_gradients, std::span<math::Vec3> attached_moments);

}  // namespace roam::gps
