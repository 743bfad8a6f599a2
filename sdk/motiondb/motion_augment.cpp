#include "motiondb/motion_augment.h"

#include <vector>

#include "ik/two_bone_ik.h"
#include "motion/resample.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"

namespace roam::sdk {
namespace {

using math::Quat;
using math::Vec3;

// A rotation seen in the mirror x -> -x: M R M keeps the x component of the axis.
Quat MirrorRotation(const Quat& q) { return Quat(q.w(), q.x(), -q.y(), -q.z()); }

}  // namespace

Clip MirrorClip(const Clip& clip) {
  Clip out = clip;
  const int joints = clip.skeleton.JointCount();
  const bool canonical = joints == kCanonicalJointCount;
  for (int f = 0; f < clip.FrameCount(); ++f) {
    out.root_translations[f].x() = -clip.root_translations[f].x();
    for (int j = 0; j < joints; ++j) {
      const int m = canonical ? MirrorJoint(j) : j;
      out.Rotation(f, m) = MirrorRotation(clip.Rotation(f, j));
      if (clip.HasLocalTranslations()) {
        Vec3 t = clip.local_translations[f * joints + j];
        t.x() = -t.x();
        out.local_translations[f * joints + m] = t;
      }
    }
  }
  return out;
}

Status TimeWarpClip(const Clip& clip, float speed, Clip* out) {
  if (!(speed > 0.1f && speed < 10.0f)) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "time warp speed out of (0.1, 10)");
  // Resampling at fps / speed covers the same duration with 1/speed as many frames per second;
  // relabelled at fps, it plays `speed` times faster.
  ROAM_RETURN_IF_ERROR(ResampleClip(clip, clip.fps / speed, out));
  out->fps = clip.fps;
  return Status::Ok();
}

Status LiftPelvis(std::span<const float> lift, bool keep_feet, Clip* clip) {
  const int n = clip->FrameCount(), joints = clip->skeleton.JointCount();
  if (static_cast<int>(lift.size()) != n) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "one lift per frame expected");
  if (keep_feet && joints != kCanonicalJointCount)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "leg refitting needs the canonical skeleton");
  std::vector<Quat> world(joints), world_after(joints);
  std::vector<Vec3> pos(joints), pos_after(joints);
  const int legs[2][3] = {{kLeftUpLeg, kLeftLeg, kLeftFoot}, {kRightUpLeg, kRightLeg, kRightFoot}};
  for (int f = 0; f < n; ++f) {
    if (lift[f] == 0.0f) continue;
    if (keep_feet) ClipFrameForwardKinematics(*clip, f, world, pos);
    clip->root_translations[f].y() += lift[f];
    if (!keep_feet) continue;
    ClipFrameForwardKinematics(*clip, f, world_after, pos_after);
    for (const auto& leg : legs) {
      const int hip = leg[0], knee = leg[1], ankle = leg[2];
      // Bend hint for a straight leg: the knee bends toward the foot's forward direction.
      const Vec3 pole = (world_after[ankle] * Vec3::UnitZ()).cross(pos_after[ankle] - pos_after[hip]);
      const TwoBoneIkResult ik = SolveTwoBoneIk(pos_after[hip], pos_after[knee], pos_after[ankle], pos[ankle], pole);
      const Quat hip_world = ik.root_delta * world_after[hip];
      const Quat knee_world = ik.mid_delta * world_after[knee];
      const int parent = clip->skeleton.parents[hip];
      clip->Rotation(f, hip) = (world_after[parent].conjugate() * hip_world).normalized();
      clip->Rotation(f, knee) = (hip_world.conjugate() * knee_world).normalized();
      clip->Rotation(f, ankle) = (knee_world.conjugate() * world[ankle]).normalized();
    }
  }
  return Status::Ok();
}

}  // namespace roam::sdk
