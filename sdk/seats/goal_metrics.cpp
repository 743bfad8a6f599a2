#include "seats/goal_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gps/body_capsules.h"
#include "math/rotation.h"
#include "skeleton/forward_kinematics.h"

namespace roam::sdk {
namespace {

using math::Vec3;

// Möller–Trumbore, downward ray from `origin`; the hit distance or +inf.
float DownwardHit(const TriangleMesh& mesh, const Vec3& origin) {
  const Vec3 dir(0.0f, -1.0f, 0.0f);
  float best = std::numeric_limits<float>::infinity();
  for (int t = 0; t < mesh.TriangleCount(); ++t) {
    const Vec3& a = mesh.positions[mesh.indices[3 * t]];
    const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
    const Vec3 e1 = b - a, e2 = c - a, p = dir.cross(e2);
    const float det = e1.dot(p);
    if (std::abs(det) < 1e-12f) continue;
    const Vec3 s = origin - a;
    const float u = s.dot(p) / det;
    if (u < 0.0f || u > 1.0f) continue;
    const Vec3 q = s.cross(e1);
    const float v = dir.dot(q) / det;
    if (v < 0.0f || u + v > 1.0f) continue;
    const float d = e2.dot(q) / det;
    if (d > 0.0f) best = std::min(best, d);
  }
  return best;
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection §5.1.5).
float TriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec3 bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const float denom = 1.0f / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Distance from p to the nearest triangle (brute force: the judge runs offline, a few
// hundred points per pose).
float MeshDistance(const TriangleMesh& mesh, const Vec3& p) {
  float best = std::numeric_limits<float>::infinity();
  for (int t = 0; t < mesh.TriangleCount(); ++t) {
    best = std::min(best, TriangleDistance(p, mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                                           mesh.positions[mesh.indices[3 * t + 2]]));
  }
  return best;
}

}  // namespace

std::vector<Vec3> JointPositions(const gps::SpdPose& pose) {
  const auto p = gps::SpdPoseJointPositions(pose);
  return {p.begin(), p.end()};
}

std::vector<Vec3> SkeletonCheckPoints(std::span<const Vec3> p) {
  std::vector<Vec3> out;
  const Skeleton& s = CanonicalSkeleton();
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    if (j != kHeadEnd && j != kLeftHandEnd && j != kRightHandEnd) out.push_back(p[j]);
    if (s.parents[j] >= 0 && j != kHeadEnd && j != kLeftHandEnd && j != kRightHandEnd) out.push_back(0.5f * (p[j] + p[s.parents[j]]));
  }
  return out;
}

void BodySpheres(std::span<const Vec3> p, std::vector<Vec3>* centres, std::vector<float>* radii) {
  centres->clear();
  radii->clear();
  const Skeleton& s = CanonicalSkeleton();
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const float r = gps::kCanonicalBodyRadius[j];
    if (r == 0.0f) continue;
    centres->push_back(p[j]);
    radii->push_back(r);
    if (!gps::HasBoneCapsule(j)) continue;
    const int parent = s.parents[j];
    const float rp = gps::kCanonicalBodyRadius[parent];
    for (float t : {0.25f, 0.5f, 0.75f}) {
      centres->push_back(p[parent] + t * (p[j] - p[parent]));
      radii->push_back(rp + t * (r - rp));
    }
  }
}

bool IsPlausibleGoal(const GoalPoseMetrics& m, bool has_backrest) {
  return m.hip_clearance >= 0.03f && m.hip_clearance <= 0.25f && m.max_penetration <= 0.02f && std::abs(m.lowest_foot) <= 0.05f &&
         m.torso_up >= 0.7f && (!has_backrest || m.facing_cos >= 0.7f);
}

bool HasBackrest(const std::string& category, const TriangleMesh& seat, float floor) {
  if (category == "stool" || category == "bench") return false;
  float high = -std::numeric_limits<float>::infinity();
  for (const Vec3& p : seat.positions) high = std::max(high, p.y());
  return high - floor >= 0.6f;
}

Status GoalPoseJudge::Create(const TriangleMesh& seat, const Vec3& front, float floor, std::unique_ptr<GoalPoseJudge>* out) {
  std::unique_ptr<GoalPoseJudge> judge(new GoalPoseJudge());
  ROAM_RETURN_IF_ERROR(WindingNumberTree::Build(seat, 2.0f, &judge->winding_));
  judge->mesh_ = seat;
  judge->front_ = Vec3(front.x(), 0.0f, front.z()).normalized();
  judge->floor_ = floor;
  *out = std::move(judge);
  return Status::Ok();
}

GoalPoseMetrics GoalPoseJudge::Measure(const gps::SpdPose& pose) const {
  const std::vector<Vec3> p = JointPositions(pose);
  GoalPoseMetrics m;
  m.hip_clearance = DownwardHit(mesh_, p[kHips]);
  for (const Vec3& q : SkeletonCheckPoints(p)) {
    if (winding_->WindingNumber(q) <= 0.5) continue;
    ++m.points_inside;
    m.max_penetration = std::max(m.max_penetration, MeshDistance(mesh_, q));
  }
  // A sphere of radius r at c reaches r − d into the seat when its centre is outside at
  // distance d, and r + d when the centre itself is inside.
  std::vector<Vec3> centres;
  std::vector<float> radii;
  BodySpheres(p, &centres, &radii);
  for (size_t i = 0; i < centres.size(); ++i) {
    const float d = MeshDistance(mesh_, centres[i]);
    const bool inside = winding_->WindingNumber(centres[i]) > 0.5;
    m.body_penetration = std::max(m.body_penetration, inside ? radii[i] + d : radii[i] - d);
  }
  m.lowest_foot = std::min({p[kLeftToeBase].y(), p[kRightToeBase].y(), p[kLeftFoot].y() - kCanonicalAnkleHeight,
                            p[kRightFoot].y() - kCanonicalAnkleHeight}) - floor_;
  m.facing_cos = gps::PelvisForward(p).dot(front_);
  m.torso_up = gps::TorsoUp(p);
  return m;
}

}  // namespace roam::sdk
