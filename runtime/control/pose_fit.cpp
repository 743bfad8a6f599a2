#include "control/pose_fit.h"

#include <array>
#include <cmath>

#include "math/rotation.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::control {
namespace {

using math::Quat;
using math::Vec3;

// The one child a joint's bone aims at; -1 for leaves and for joints with several children
// (hips, chest), whose rotation comes from the predicted axes alone.
std::array<int, kCanonicalJointCount> AimChildren() {
  std::array<int, kCanonicalJointCount> child;
  std::array<int, kCanonicalJointCount> count{};
  child.fill(-1);
  const Skeleton& s = CanonicalSkeleton();
  for (int j = 1; j < s.JointCount(); ++j) {
    ++count[s.parents[j]];
    child[s.parents[j]] = j;
  }
  for (int j = 0; j < s.JointCount(); ++j)
    if (count[j] != 1) child[j] = -1;
  return child;
}

}  // namespace

Quat RotationFromAxes(const Vec3& forward, const Vec3& up, const Quat& fallback) {
  const float fn = forward.norm();
  if (!(fn > 1e-6f) || !std::isfinite(fn)) return fallback;
  const Vec3 z = forward / fn;
  Vec3 y = up - up.dot(z) * z;
  const float yn = y.norm();
  if (!(yn > 1e-6f)) return fallback;
  y /= yn;
  math::Mat3 m;
  m.col(0) = y.cross(z);
  m.col(1) = y;
  m.col(2) = z;
  return Quat(m).normalized();
}

bool PoseFitJob::Run() const {
  const Skeleton& s = CanonicalSkeleton();
  const size_t n = static_cast<size_t>(s.JointCount());
  if (target_positions.size() != n || target_rotations.size() != n || world_rotations.size() != n ||
      world_positions.size() != n)
    return false;
  static const std::array<int, kCanonicalJointCount> aim = AimChildren();
  for (int j = 0; j < s.JointCount(); ++j) {
    world_positions[j] = j == 0 ? target_positions[0]
                                : Vec3(world_positions[s.parents[j]] + world_rotations[s.parents[j]] * s.rest_offsets[j]);
    Quat r = target_rotations[j].normalized();
    const int c = aim[j];
    if (c >= 0) {
      const Vec3 bone = r * s.rest_offsets[c];
      const Vec3 wanted = target_positions[c] - world_positions[j];
      if (bone.squaredNorm() > 1e-10f && wanted.squaredNorm() > 1e-10f) r = (math::ShortestArc(bone, wanted) * r).normalized();
    }
    world_rotations[j] = r;
  }
  return true;
}

void LocalFromWorld(std::span<const Quat> world, std::span<Quat> local) {
  const Skeleton& s = CanonicalSkeleton();
  for (int j = 0; j < s.JointCount(); ++j)
    local[j] = j == 0 ? world[0] : Quat((world[s.parents[j]].conjugate() * world[j]).normalized());
}

}  // namespace roam::control
