#include "retarget/host_rig.h"

#include <algorithm>
#include <cmath>

#include "math/rotation.h"
#include "retarget/joint_map.h"
#include "skeleton/canonical_skeleton.h"

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

bool IsAncestor(const std::vector<int>& parents, int ancestor, int joint) {
  for (int j = parents[joint]; j >= 0; j = parents[j])
    if (j == ancestor) return true;
  return false;
}

}  // namespace

Status HostRig::Create(const Skeleton& s, std::span<const Quat> rest_rotations, std::span<const int> canonical, HostRig* out) {
  const int n = s.JointCount();
  if (n < 1) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: no joints");
  if (!rest_rotations.empty() && static_cast<int>(rest_rotations.size()) != n)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: rest rotations do not match the joint count");
  if (!canonical.empty() && static_cast<int>(canonical.size()) != n)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: the canonical map does not match the joint count");
  HostRig rig;
  rig.parents_ = s.parents;
  rig.rest_translations_ = s.rest_offsets;
  rig.rest_rotations_.assign(n, Quat::Identity());
  for (int j = 0; j < n; ++j) {
    if (s.parents[j] >= j || s.parents[j] < -1 || (j > 0 && s.parents[j] < 0))
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: joint " + std::to_string(j) + " needs one parent with a lower index (only joint 0 is a root)");
    if (!s.rest_offsets[j].allFinite()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: a rest translation is not finite");
    if (!rest_rotations.empty()) {
      if (!rest_rotations[j].coeffs().allFinite() || rest_rotations[j].norm() < 1e-6f)
        return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: a rest rotation is not a finite non-zero quaternion");
      rig.rest_rotations_[j] = rest_rotations[j].normalized();
    }
  }
  rig.canonical_.assign(n, -1);
  if (!canonical.empty()) {
    std::vector<bool> used(kCanonicalJointCount, false);
    for (int j = 0; j < n; ++j) {
      if (canonical[j] < -1 || canonical[j] >= kCanonicalJointCount)
        return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: canonical joint index out of range");
      if (canonical[j] >= 0 && used[canonical[j]])
        return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: two host joints map to one canonical joint");
      if (canonical[j] >= 0) used[canonical[j]] = true;
      rig.canonical_[j] = canonical[j];
    }
  } else {
    const auto map = JointMapForSkeleton(s);
    if (!map)
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT,
                           "host skeleton: joint names match no shipped joint map (canonical, Bandai, CMU, HDM05); pass canonical_joints");
    const std::vector<ResolvedPoint> points = ResolveJointMap(*map, s);
    for (int c = 0; c < kCanonicalJointCount; ++c)
      if (points[c].valid() && points[c].b < 0 && rig.canonical_[points[c].a] < 0) rig.canonical_[points[c].a] = c;
  }
  rig.hips_ = -1;
  for (int j = 0; j < n; ++j)
    if (rig.canonical_[j] == kHips) rig.hips_ = j;
  if (rig.hips_ < 0) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "host skeleton: no joint maps to the canonical Hips");

  // Rest pose in world space.
  std::vector<Quat> world(n);
  std::vector<Vec3> pos(n);
  for (int j = 0; j < n; ++j) {
    const int p = rig.parents_[j];
    world[j] = p < 0 ? rig.rest_rotations_[j] : Quat(world[p] * rig.rest_rotations_[j]);
    pos[j] = p < 0 ? rig.rest_translations_[j] : Vec3(pos[p] + world[p] * rig.rest_translations_[j]);
  }
  const Skeleton& canon = CanonicalSkeleton();
  std::vector<Vec3> canon_rest(kCanonicalJointCount);
  for (int c = 0; c < kCanonicalJointCount; ++c)
    canon_rest[c] = canon.parents[c] < 0 ? canon.rest_offsets[c] : Vec3(canon_rest[canon.parents[c]] + canon.rest_offsets[c]);

  // Aim: the nearest mapped host descendant whose canonical joint descends from this one's
  // (ties: the lower canonical index, so the hips aim up the spine, the chest at the neck).
  rig.aim_.assign(n, -1);
  rig.aim_local_.assign(n, Vec3::Zero());
  rig.align_.assign(n, Quat::Identity());
  for (int i = 0; i < n; ++i) {
    const int c = rig.canonical_[i];
    if (c < 0) continue;
    int best = -1, best_depth = 1 << 30;
    for (int j = i + 1; j < n; ++j) {
      const int cj = rig.canonical_[j];
      if (cj < 0 || !IsAncestor(rig.parents_, i, j) || !IsAncestor(canon.parents, c, cj)) continue;
      int depth = 0;
      for (int k = rig.parents_[j]; k != i; k = rig.parents_[k]) ++depth;
      if (depth < best_depth || (depth == best_depth && cj < rig.canonical_[best])) best = j, best_depth = depth;
    }
    Quat align = Quat::Identity();
    if (best >= 0) {
      const Vec3 host_dir = pos[best] - pos[i];
      const Vec3 canon_dir = canon_rest[rig.canonical_[best]] - canon_rest[c];
      if (host_dir.squaredNorm() > 1e-10f && canon_dir.squaredNorm() > 1e-10f) {
        align = math::ShortestArc(host_dir, canon_dir);
        rig.aim_[i] = best;
        rig.aim_local_[i] = world[i].conjugate() * host_dir;
      }
    }
    // At rest: host world = align^-1 * canonical rest (identity) ... so at run time the host
    // joint's world rotation is canonical_world * align * host_rest_world.
    rig.align_[i] = (align * world[i]).normalized();
  }
  // Scale by leg length (hip to ankle), when the host has both leg joints mapped.
  int up = -1, knee = -1, ankle = -1;
  for (int j = 0; j < n; ++j) {
    if (rig.canonical_[j] == kLeftUpLeg) up = j;
    if (rig.canonical_[j] == kLeftLeg) knee = j;
    if (rig.canonical_[j] == kLeftFoot) ankle = j;
  }
  if (up >= 0 && knee >= 0 && ankle >= 0) {
    const float leg = (pos[knee] - pos[up]).norm() + (pos[ankle] - pos[knee]).norm();
    if (leg > 1e-4f) rig.scale_ = leg / CanonicalLegLength();
  }
  *out = std::move(rig);
  return Status::Ok();
}

int HostRig::MappedJointCount() const {
  return static_cast<int>(std::count_if(canonical_.begin(), canonical_.end(), [](int c) { return c >= 0; }));
}

bool HostRig::Retarget(std::span<const Quat> canonical_world, std::span<const Vec3> canonical_positions, const Vec3& host_hips,
                       std::span<Quat> local, std::span<Quat> world, std::span<Vec3> positions) const {
  const size_t n = parents_.size();
  if (canonical_world.size() != static_cast<size_t>(kCanonicalJointCount) || canonical_positions.size() != canonical_world.size() ||
      local.size() != n || world.size() != n || positions.size() != n)
    return false;
  for (size_t i = 0; i < n; ++i) {
    const int p = parents_[i];
    positions[i] = p < 0 ? rest_translations_[i] : Vec3(positions[p] + world[p] * rest_translations_[i]);
    const int c = canonical_[i];
    if (c < 0) {
      world[i] = p < 0 ? rest_rotations_[i] : Quat((world[p] * rest_rotations_[i]).normalized());
      continue;
    }
    Quat r = (canonical_world[c] * align_[i]).normalized();
    if (aim_[i] >= 0) {
      const Vec3 bone = r * aim_local_[i];
      const Vec3 wanted = canonical_positions[canonical_[aim_[i]]] - canonical_positions[c];
      if (bone.squaredNorm() > 1e-10f && wanted.squaredNorm() > 1e-10f) r = (math::ShortestArc(bone, wanted) * r).normalized();
    }
    world[i] = r;
  }
  const Vec3 shift = host_hips - positions[hips_];
  for (size_t i = 0; i < n; ++i) {
    positions[i] += shift;
    const int p = parents_[i];
    local[i] = p < 0 ? world[i] : Quat((world[p].conjugate() * world[i]).normalized());
  }
  return true;
}

Vec3 HostRootMotion::Advance(const Vec3& hips, float scale, float goal_weight) {
  if (started) {
    const Vec3 step = hips - last;
    offset += (scale - 1.0f) * Vec3(step.x(), 0.0f, step.z());
  }
  offset *= 1.0f - std::clamp(goal_weight, 0.0f, 1.0f);
  last = hips;
  started = true;
  return Place(hips, offset, scale);
}

Vec3 HostRootMotion::Place(const Vec3& hips, const Vec3& offset, float scale) {
  return Vec3(hips.x() + offset.x(), scale * hips.y(), hips.z() + offset.z());
}

}  // namespace roam
