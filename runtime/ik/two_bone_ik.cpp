#include "ik/two_bone_ik.h"

#include <algorithm>
#include <cmath>

namespace roam {
namespace {

using math::Quat;
using math::Vec3;

float SafeAngle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f));
}

}  // namespace

TwoBoneIkResult SolveTwoBoneIk(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& t, const Vec3& pole) {
  TwoBoneIkResult result;
  const float lab = (b - a).norm(), lcb = (c - b).norm();
  if (lab < 1e-6f || lcb < 1e-6f) return result;
  constexpr float kEps = 1e-4f;
  const float wanted = (t - a).norm();
  result.reached = wanted <= lab + lcb - kEps && wanted >= std::fabs(lab - lcb) + kEps;
  const float lat = std::clamp(wanted, std::fabs(lab - lcb) + kEps, lab + lcb - kEps);
  // Current and wanted interior angles at the root (between root->end and root->mid) and at
  // the mid joint (between mid->root and mid->end), by the law of cosines.
  const float root_angle0 = SafeAngle(c - a, b - a);
  const float mid_angle0 = SafeAngle(a - b, c - b);
  const float root_angle1 = std::acos(std::clamp((lab * lab + lat * lat - lcb * lcb) / (2 * lab * lat), -1.0f, 1.0f));
  const float mid_angle1 = std::acos(std::clamp((lab * lab + lcb * lcb - lat * lat) / (2 * lab * lcb), -1.0f, 1.0f));
  Vec3 bend = (c - a).cross(b - a);
  if (bend.squaredNorm() < 1e-10f) bend = pole;
  if (bend.squaredNorm() < 1e-10f) return result;
  bend.normalize();
  const Quat open_root(Eigen::AngleAxisf(root_angle1 - root_angle0, bend));
  const Quat open_mid(Eigen::AngleAxisf(mid_angle1 - mid_angle0, bend));
  // Then swing the whole chain so root->end points at the target.
  const Vec3 end_after = a + open_root * (b - a) + open_root * (open_mid * (c - b));
  const Quat swing = Quat::FromTwoVectors(end_after - a, t - a);
  result.root_delta = (swing * open_root).normalized();
  result.mid_delta = (swing * open_root * open_mid).normalized();
  return result;
}

}  // namespace roam
