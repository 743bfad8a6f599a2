#include "eval/shape_change.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gps/seat_region.h"
#include "math/rotation.h"

namespace roam::sdk {
namespace {

using math::Quat;
using math::Vec3;

Quat Yaw(float yaw) { return Quat(Eigen::AngleAxisf(yaw, Vec3::UnitY())); }

double MeanNearest(std::span<const Vec3> from, std::span<const Vec3> to) {
  double sum = 0.0;
  for (const Vec3& p : from) {
    float best = std::numeric_limits<float>::infinity();
    for (const Vec3& q : to) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

Vec3 ObjectFrame::ToLocal(const Vec3& world) const { return Yaw(-yaw) * (world - origin); }

Status ObjectFrameOf(std::span<const Vec3> cloud, ObjectFrame* out) {
  if (cloud.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ObjectFrameOf: empty cloud");
  Vec3 low = Vec3::Constant(std::numeric_limits<float>::infinity()), high = -low;
  for (const Vec3& p : cloud) low = low.cwiseMin(p), high = high.cwiseMax(p);
  out->origin = Vec3(0.5f * (low.x() + high.x()), low.y(), 0.5f * (low.z() + high.z()));
  gps::SeatRegion region;
  ROAM_RETURN_IF_ERROR(gps::BuildSeatRegion(cloud, &region));
  out->yaw = region.has_front ? std::atan2(region.front.x(), region.front.z()) : 0.0f;
  return Status::Ok();
}

Status ChamferDistance(std::span<const Vec3> a, std::span<const Vec3> b, float* out) {
  if (a.empty() || b.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ChamferDistance: empty cloud");
  *out = static_cast<float>(0.5 * (MeanNearest(a, b) + MeanNearest(b, a)));
  return Status::Ok();
}

PoseChange MeasurePoseChange(const gps::SpdPose& pose, const ObjectFrame& frame, const gps::SpdPose& reference,
                             const ObjectFrame& reference_frame) {
  std::array<Quat, kCanonicalJointCount> local, world, ref_local, ref_world;
  std::array<Vec3, kCanonicalJointCount> p, q;
  gps::SpdPoseForwardKinematics(pose, local, world, p);
  gps::SpdPoseForwardKinematics(reference, ref_local, ref_world, q);
  // The pelvis rotation in each object's frame; root-aligned joints are expressed in it.
  const Quat root = Yaw(-frame.yaw) * world[kHips], ref_root = Yaw(-reference_frame.yaw) * ref_world[kHips];
  PoseChange c;
  c.root_translation = (frame.ToLocal(p[kHips]) - reference_frame.ToLocal(q[kHips])).norm();
  c.root_orientation = root.angularDistance(ref_root);
  double sum = 0.0;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const Vec3 a = world[kHips].conjugate() * (p[j] - p[kHips]);
    const Vec3 b = ref_world[kHips].conjugate() * (q[j] - q[kHips]);
    sum += (a - b).norm();
  }
  c.joint_position = static_cast<float>(sum / kCanonicalJointCount);
  return c;
}

}  // namespace roam::sdk
