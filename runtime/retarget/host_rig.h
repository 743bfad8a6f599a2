// Driving a host's own skeleton from canonical poses (docs/animation.md §6), so a game can
// animate its rig without retraining: rest-pose-aligned rotation transfer plus root scaling
// by leg length.
//   - Each host joint mapped to a canonical joint takes that joint's world rotation, composed
//     with the rotation that aligns the two rest poses (so an A-pose rig works like a T-pose).
//   - Where a mapped host joint has a mapped descendant, its bone is then aimed exactly along
//     the canonical bone between the two, so every mapped bone keeps its world direction
//     even across joints one skeleton has and the other lacks (a spine with fewer joints).
//   - Unmapped host joints (twist bones, fingers, a floor-level root) keep their rest
//     rotation relative to their parent.
// Built once per character (it allocates); Retarget() does not allocate.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "motion/clip.h"

namespace roam {

class HostRig {
 public:
  // `skeleton`: names, parents, rest offsets (the host's rest local translations).
  // `rest_rotations`: rest local rotations, one per joint (empty: identity).
  // `canonical`: per host joint the canonical joint it is, or -1 (empty: from the joint
  // names through the shipped joint maps: canonical, Bandai, CMU, HDM05 names).
  static Status Create(const Skeleton& skeleton, std::span<const math::Quat> rest_rotations, std::span<const int> canonical,
                       HostRig* out);

  int JointCount() const { return static_cast<int>(parents_.size()); }
  int MappedJointCount() const;
  int CanonicalOf(int host_joint) const { return canonical_[host_joint]; }
  int HostHips() const { return hips_; }
  // The mapped descendant whose direction this joint's rotation aims exactly, or -1.
  int AimOf(int host_joint) const { return aim_[host_joint]; }
  // Host leg length / canonical leg length: the root motion is scaled by it.
  float Scale() const { return scale_; }

  // Host pose from a canonical pose (world rotations and positions, kCanonicalJointCount each)
  // with the host's hips placed at `host_hips` (world). Outputs: one per host joint.
  bool Retarget(std::span<const math::Quat> canonical_world, std::span<const math::Vec3> canonical_positions,
                const math::Vec3& host_hips, std::span<math::Quat> local_rotations, std::span<math::Quat> world_rotations,
                std::span<math::Vec3> world_positions) const;

 private:
  std::vector<int> parents_;
  std::vector<math::Vec3> rest_translations_;
  std::vector<math::Quat> rest_rotations_;
  std::vector<int> canonical_;     // per host joint, -1 unmapped
  std::vector<int> aim_;           // per host joint: the mapped descendant its bone aims at, -1 none
  std::vector<math::Vec3> aim_local_;  // that descendant's rest position in this joint's frame
  std::vector<math::Quat> align_;  // per host joint: rest alignment * host rest world rotation
  int hips_ = 0;
  float scale_ = 1.0f;
};

// Where the host's hips go: the canonical hips' path with its steps scaled by the rig's leg
// ratio (so a shorter rig takes shorter steps and its planted feet stay planted), and the
// height scaled too. The scaled path drifts from the canonical one by (scale - 1) times the
// distance walked; `goal_weight` (the bidirectional blending weight) pulls it back, so a
// character that reaches its goal pose reaches it with the host rig too.
struct HostRootMotion {
  math::Vec3 offset = math::Vec3::Zero();  // host hips xz - canonical hips xz
  math::Vec3 last = math::Vec3::Zero();
  bool started = false;
  // Once per network frame, with that frame's canonical hips; returns the host hips.
  math::Vec3 Advance(const math::Vec3& canonical_hips, float scale, float goal_weight);
  // The host hips for a canonical hips position between frames, with a given offset.
  static math::Vec3 Place(const math::Vec3& canonical_hips, const math::Vec3& offset, float scale);
};

}  // namespace roam
