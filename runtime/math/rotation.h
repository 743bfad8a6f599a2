// Rotation conversions: quaternion <-> rotation vector (axis-angle), Euler angles in any of
// the six Tait-Bryan orders, and the continuous 6D representation used inside networks.
#pragma once
#include <optional>
#include <string_view>

#include "math/types.h"

namespace roam::math {

// Intrinsic order as BVH writes it: "ZXY" means R = Rz(a0) * Rx(a1) * Ry(a2), angles given
// in that order. Column vectors: v_parent = R * v_child.
enum class EulerOrder { kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

// Parses "XYZ", "zxy", ... ; nullopt for anything that is not a permutation of XYZ.
std::optional<EulerOrder> EulerOrderFromString(std::string_view axes);
// Axis index (0 = X, 1 = Y, 2 = Z) of the i-th rotation of an order.
int EulerAxis(EulerOrder order, int i);

// angles[i] (radians) is the rotation about axis EulerAxis(order, i).
Quat QuatFromEuler(const Vec3& angles, EulerOrder order);
// Inverse of QuatFromEuler; the middle angle lies in [-pi/2, pi/2].
Vec3 EulerFromQuat(const Quat& q, EulerOrder order);

// Rotation vector: axis * angle (radians), angle in [0, pi].
Quat QuatFromRotationVector(const Vec3& v);
Vec3 RotationVectorFromQuat(const Quat& q);

// 6D: the first two columns of the rotation matrix (Zhou et al. 2019), and back through
// Gram-Schmidt, so any 6-vector with independent halves maps to a valid rotation.
Vec6 SixDFromQuat(const Quat& q);
Quat QuatFromSixD(const Vec6& v);

// Skew-symmetric cross-product matrix: Skew(a) * b == a.cross(b).
Mat3 Skew(const Vec3& a);
// Right Jacobian of SO(3) at rotation vector v: Exp(v + dv) ~= Exp(v) * Exp(Jr(v) * dv).
Mat3 RightJacobian(const Vec3& v);

// The rotation that takes frame (a_from, b_from) onto (a_to, b_to): a_from maps exactly to
// a_to's direction, b is used only for the twist about a. When a b vector is nearly
// parallel to its a, returns nullopt (no twist information).
std::optional<Quat> RotationFromTwoVectors(const Vec3& a_from, const Vec3& b_from, const Vec3& a_to,
                                           const Vec3& b_to);
// An angle in radians brought into [-pi, pi).
float WrapAngle(float radians);

// Shortest-arc rotation taking direction `from` onto direction `to`.
Quat ShortestArc(const Vec3& from, const Vec3& to);

// Flips q to the hemisphere of `reference` so interpolation takes the short way.
inline Quat SameHemisphere(const Quat& q, const Quat& reference) {
  return q.dot(reference) < 0.0f ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace roam::math
