#include "math/rotation.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace roam::math {
namespace {

// Axis triples per order; the parity decides the signs of the Euler extraction.
constexpr std::array<std::array<int, 3>, 6> kOrderAxes = {{
    {0, 1, 2},  // XYZ
    {0, 2, 1},  // XZY
    {1, 0, 2},  // YXZ
    {1, 2, 0},  // YZX
    {2, 0, 1},  // ZXY
    {2, 1, 0},  // ZYX
}};

bool IsEvenPermutation(EulerOrder order) {
  const auto& a = kOrderAxes[static_cast<int>(order)];
  return (a[1] - a[0] + 3) % 3 == 1;  // XYZ, YZX, ZXY are cyclic shifts
}

Quat AxisRotation(int axis, float angle) { return Quat(Eigen::AngleAxisf(angle, Vec3::Unit(axis))); }

}  // namespace

std::optional<EulerOrder> EulerOrderFromString(std::string_view axes) {
  if (axes.size() != 3) return std::nullopt;
  std::array<int, 3> wanted{};
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(axes[i])));
    if (c < 'X' || c > 'Z') return std::nullopt;
    wanted[i] = c - 'X';
  }
  for (int o = 0; o < 6; ++o) {
    if (kOrderAxes[o] == wanted) return static_cast<EulerOrder>(o);
  }
  return std::nullopt;  // a repeated axis (e.g. "XYX") is not a Tait-Bryan order
}

int EulerAxis(EulerOrder order, int i) { return kOrderAxes[static_cast<int>(order)][i]; }

Quat QuatFromEuler(const Vec3& angles, EulerOrder order) {
  const auto& a = kOrderAxes[static_cast<int>(order)];
  return (AxisRotation(a[0], angles[0]) * AxisRotation(a[1], angles[1]) * AxisRotation(a[2], angles[2])).normalized();
}

Vec3 EulerFromQuat(const Quat& q, EulerOrder order) {
  const auto& ax = kOrderAxes[static_cast<int>(order)];
  const int i = ax[0], j = ax[1], k = ax[2];
  const float sign = IsEvenPermutation(order) ? 1.0f : -1.0f;
  const Mat3 r = q.normalized().toRotationMatrix();
  const float sin_middle = std::clamp(sign * r(i, k), -1.0f, 1.0f);
  Vec3 out;
  out[1] = std::asin(sin_middle);
  if (std::abs(sin_middle) < 0.99999f) {
    out[0] = std::atan2(-sign * r(j, k), r(k, k));
    out[2] = std::atan2(-sign * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a0 + a2 (or a0 - a2) is defined; put it all in a0.
    out[0] = std::atan2(sign * r(k, j), r(j, j));
    out[2] = 0.0f;
  }
  return out;
}

Quat QuatFromRotationVector(const Vec3& v) {
  const float angle = v.norm();
  if (angle < 1e-8f) return Quat(1.0f, 0.5f * v.x(), 0.5f * v.y(), 0.5f * v.z()).normalized();
  return Quat(Eigen::AngleAxisf(angle, v / angle));
}

Vec3 RotationVectorFromQuat(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0f) q = Quat(-q.w(), -q.x(), -q.y(), -q.z());  // angle in [0, pi]
  const Vec3 xyz = q.vec();
  const float s = xyz.norm();
  if (s < 1e-7f) return 2.0f * xyz / q.w();  // small-angle limit of angle/sin(angle/2)
  const float angle = 2.0f * std::atan2(s, q.w());
  return xyz * (angle / s);
}

Vec6 SixDFromQuat(const Quat& q) {
  const Mat3 r = q.normalized().toRotationMatrix();
  Vec6 out;
  out << r.col(0), r.col(1);
  return out;
}

Quat QuatFromSixD(const Vec6& v) {
  const Vec3 b1 = v.head<3>().normalized();
  const Vec3 a2 = v.tail<3>();
  const Vec3 b2 = (a2 - b1.dot(a2) * b1).normalized();
  Mat3 r;
  r << b1, b2, b1.cross(b2);
  return Quat(r).normalized();
}

Mat3 Skew(const Vec3& a) {
  Mat3 m;
  m << 0.0f, -a.z(), a.y(), a.z(), 0.0f, -a.x(), -a.y(), a.x(), 0.0f;
  return m;
}

Mat3 RightJacobian(const Vec3& v) {
  const float theta = v.norm();
  const Mat3 k = Skew(v);
  if (theta < 1e-4f) return Mat3::Identity() - 0.5f * k + (1.0f / 6.0f) * k * k;
  const float t2 = theta * theta;
  return Mat3::Identity() - ((1.0f - std::cos(theta)) / t2) * k + ((theta - std::sin(theta)) / (t2 * theta)) * k * k;
}

namespace {
// Orthonormal frame whose first axis is a and whose second lies in the (a, b) plane.
std::optional<Mat3> FrameFromTwoVectors(const Vec3& a, const Vec3& b) {
  const float a_len = a.norm();
  if (!(a_len > 1e-8f)) return std::nullopt;
  const Vec3 e1 = a / a_len;
  const Vec3 b_perp = b - b.dot(e1) * e1;
  // Below ~6 degrees between a and b the twist estimate is dominated by noise.
  if (!(b_perp.norm() > 0.1f * b.norm()) || !(b.norm() > 1e-8f)) return std::nullopt;
  const Vec3 e2 = b_perp.normalized();
  Mat3 frame;
  frame << e1, e2, e1.cross(e2);
  return frame;
}
}  // namespace

std::optional<Quat> RotationFromTwoVectors(const Vec3& a_from, const Vec3& b_from, const Vec3& a_to, const Vec3& b_to) {
  const auto from = FrameFromTwoVectors(a_from, b_from);
  const auto to = FrameFromTwoVectors(a_to, b_to);
  if (!from || !to) return std::nullopt;
  return Quat(Mat3(*to * from->transpose())).normalized();
}

float WrapAngle(float a) {
  a = std::fmod(a + kPi, 2.0f * kPi);
  if (a < 0.0f) a += 2.0f * kPi;
  return a - kPi;
}

Quat ShortestArc(const Vec3& from, const Vec3& to) { return Quat::FromTwoVectors(from, to).normalized(); }

}  // namespace roam::math
