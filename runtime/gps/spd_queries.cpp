#include "gps/spd_queries.h"

#include <cmath>

#include "common/random.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::gps {
namespace {

struct Limb {
  int proximal, distal;
};
constexpr Limb kLimbs[kSpdLimbCount] = {
    {kLeftUpLeg, kLeftLeg},  {kLeftLeg, kLeftFoot},  {kLeftArm, kLeftForeArm},  {kLeftForeArm, kLeftHand},
    {kRightUpLeg, kRightLeg}, {kRightLeg, kRightFoot}, {kRightArm, kRightForeArm}, {kRightForeArm, kRightHand},
};

}  // namespace

Status BuildSpdQueries(const Skeleton& skeleton, const SpdQueryOptions& options, float ndf_scale, std::vector<SpdQuery>* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSpdQueries: out is null");
  if (skeleton.JointCount() != kCanonicalJointCount || skeleton.parents != CanonicalSkeleton().parents) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSpdQueries: the skeleton is not the canonical one (docs/skeleton.md)");
  }
  if (options.samples_per_group < 1) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "BuildSpdQueries: samples_per_group must be >= 1");
  if (!(options.sigma >= 0.0f) || !std::isfinite(options.sigma) || !(ndf_scale > 0.0f) || !std::isfinite(ndf_scale) ||
      !(options.centre_jitter >= 0.0f) || !std::isfinite(options.centre_jitter)) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT,
                         "BuildSpdQueries: sigma and centre_jitter must be finite and >= 0, ndf_scale finite and > 0");
  }
  const float sigma = options.sigma * ndf_scale;
  Xoshiro256 rng(options.seed);
  // Draws in a fixed order (argument evaluation order is unspecified, so three calls in one
  // constructor would differ between compilers); an explicit return type, because `auto`
  // would return an Eigen expression over a dead temporary.
  auto sample = [&]() -> math::Vec3 {
    const float x = rng.Gaussian();
    const float y = rng.Gaussian();
    const float z = rng.Gaussian();
    return sigma * math::Vec3(x, y, z);
  };
  Xoshiro256 jitter_rng(options.seed ^ 0x9e3779b97f4a7c15ull);
  const float jitter = options.centre_jitter * ndf_scale;
  auto centre_offset = [&]() -> math::Vec3 {
    if (jitter == 0.0f) return math::Vec3::Zero();
    const float x = jitter_rng.Gaussian();
    const float y = jitter_rng.Gaussian();
    const float z = jitter_rng.Gaussian();
    return jitter * math::Vec3(x, y, z);
  };
  out->clear();
  const int n = skeleton.JointCount();
  for (int j = 0; j < n; ++j) {
    const math::Vec3 centre = centre_offset();
    for (int s = 0; s < options.samples_per_group; ++s) out->push_back({j, centre + sample(), j});
  }
  for (int l = 0; l < kSpdLimbCount && options.limb_midpoints; ++l) {
    // The bone proximal -> distal is the distal joint's rest offset in the proximal frame.
    const math::Vec3 middle = 0.5f * skeleton.rest_offsets[kLimbs[l].distal] + centre_offset();
    for (int s = 0; s < options.samples_per_group; ++s) out->push_back({kLimbs[l].proximal, middle + sample(), n + l});
  }
  return Status::Ok();
}

void SpdQueryPositions(std::span<const SpdQuery> queries, std::span<const math::Quat> world_rotations,
                       std::span<const math::Vec3> world_positions, std::span<math::Vec3> out) {
  for (size_t i = 0; i < queries.size(); ++i) {
    const SpdQuery& q = queries[i];
    out[i] = world_positions[q.joint] + world_rotations[q.joint] * q.offset;
  }
}

void FoldSpdQueryGradients(std::span<const SpdQuery> queries, std::span<const math::Vec3> query_positions,
                           std::span<const math::Vec3> world_positions, std::span<const math::Vec3> query_gradients,
                           std::span<math::Vec3> position_gradients, std::span<math::Vec3> attached_moments) {
  for (size_t i = 0; i < queries.size(); ++i) {
    const int j = queries[i].joint;
    position_gradients[j] += query_gradients[i];
    attached_moments[j] += (query_positions[i] - world_positions[j]).cross(query_gradients[i]);
  }
}

}  // namespace roam::gps
