#include "control/foot_contact_ik.h"

#include <algorithm>

#include "ik/two_bone_ik.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::control {
namespace {

struct Leg {
  int hip, knee, ankle;
};
constexpr Leg kLegs[2] = {{kLeftUpLeg, kLeftLeg, kLeftFoot}, {kRightUpLeg, kRightLeg, kRightFoot}};

// Recomputes the positions below `first` (the leg's subtree is contiguous in the canonical order).
void ForwardLeg(int first, int last, std::span<const Quat> r, std::span<Vec3> p) {
  const Skeleton& s = CanonicalSkeleton();
  for (int j = first; j <= last; ++j) p[j] = p[s.parents[j]] + r[s.parents[j]] * s.rest_offsets[j];
}

}  // namespace

float SoleHeight(std::span<const Vec3> p, int side) {
  const int ankle = side == 0 ? kLeftFoot : kRightFoot;
  return std::min({p[ankle].y() - kCanonicalAnkleHeight, p[ankle + 1].y(), p[ankle + 2].y()});
}

bool FootContactIkJob::Run() const {
  if (contacts == nullptr || locks.size() != 2 || world_rotations.size() != static_cast<size_t>(kCanonicalJointCount) ||
      world_positions.size() != world_rotations.size() || previous_positions.size() != world_rotations.size())
    return false;
  const Vec3 pole = world_rotations[kHips] * Vec3::UnitZ();  // knees bend forward
  for (int side = 0; side < 2; ++side) {
    const Leg leg = kLegs[side];
    FootLock& lock = locks[side];
    const Vec3 predicted = world_positions[leg.ankle];
    const float c = contacts[side];
    const Vec3 slip = predicted - lock.position;
    if (!lock.locked && c > settings.lock_above) {
      lock.locked = true;
      // Where the foot is seen now (no horizontal jump), on the floor: contact means the
      // ground (y = 0, the SDK's floor), even when the prediction hovers above it.
      lock.position = previous_positions[leg.ankle];
      lock.position.y() = kCanonicalAnkleHeight;
    } else if (lock.locked && (c < settings.release_below || Vec3(slip.x(), 0, slip.z()).norm() > settings.max_slip ||
                               (lock.position - world_positions[leg.hip]).norm() > settings.max_reach * CanonicalLegLength())) {
      lock.locked = false;  // contact over, or the body has moved on: a held foot would hang in the air
    }
    lock.weight = lock.locked ? std::min(1.0f, lock.weight + 1.0f / settings.fade_in_frames)
                              : std::max(0.0f, lock.weight - 1.0f / settings.fade_out_frames);
    const float w = std::clamp(lock.weight * influence, 0.0f, 1.0f);
    Vec3 target = predicted + w * (lock.position - predicted);
    // Toe clamp: lift the ankle by however far the sole would sink below the floor.
    const float sink = -(SoleHeight(world_positions, side) + (target.y() - predicted.y()));
    if (sink > 0.0f) target.y() += sink;
    if ((target - predicted).squaredNorm() < 1e-12f) continue;
    const Quat foot = world_rotations[leg.ankle];  // the foot keeps its world orientation
    const TwoBoneIkResult ik = SolveTwoBoneIk(world_positions[leg.hip], world_positions[leg.knee], predicted, target, pole);
    world_rotations[leg.hip] = (ik.root_delta * world_rotations[leg.hip]).normalized();
    world_rotations[leg.knee] = (ik.mid_delta * world_rotations[leg.knee]).normalized();
    ForwardLeg(leg.knee, leg.ankle, world_rotations, world_positions);
    world_rotations[leg.ankle] = foot;
    ForwardLeg(leg.ankle + 1, leg.ankle + 2, world_rotations, world_positions);
  }
  return true;
}

}  // namespace roam::control
