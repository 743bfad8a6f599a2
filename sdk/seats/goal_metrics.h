// How plausible a goal pose is on its seat, measured against the seat's triangle mesh (a
// procedural seat's ToMesh() or a real OBJ): the figures of the goal-pose tests and of the
// report over the 36 shared seats (docs/gps.md "Report").
#pragma once
#include <memory>
#include <span>
#include <string>

#include "geometry/mesh.h"
#include "gps/spd_energy.h"
#include "seats/winding_number.h"

namespace roam::sdk {

struct GoalPoseMetrics {
  float hip_clearance = 0.0f;   // hips to the first surface straight below (metres; +inf: none)
  int points_inside = 0;        // skeleton points inside the seat
  float max_penetration = 0.0f; // deepest of them, metres
  // The capsule body (gps/body_capsules.h) against the seat: the deepest any capsule reaches
  // into it, metres (0: it touches nothing). The evaluator's penetration measure.
  float body_penetration = 0.0f;
  float lowest_foot = 0.0f;     // lowest sole point (toe base, ankle − ankle height) above the floor
  float facing_cos = 0.0f;      // pelvis forward · the seat's front (both horizontal)
  float torso_up = 0.0f;        // the hips→neck direction's vertical part: 1 upright, 0 folded flat
};

// The goal-pose report's verdict (docs/gps-report.md): hips 3–25 cm above the surface below
// them, no skeleton point more than 2 cm inside the seat, the lowest sole within 5 cm of the
// floor, the torso within 45° of upright and, on a seat with a backrest, facing within 45°
// of away from it.
bool IsPlausibleGoal(const GoalPoseMetrics& m, bool has_backrest);
// A seat has no backrest when it is a stool or a bench, or when nothing of it rises 0.6 m
// above the floor (the shared folding chair, 0.47 m tall, is a stool).
bool HasBackrest(const std::string& category, const TriangleMesh& seat, float floor);

// The skeleton points checked for penetration: every joint except the three tips of the
// head and hands (fingertips may rest on a surface), and the midpoint of every bone.
std::vector<math::Vec3> SkeletonCheckPoints(std::span<const math::Vec3> joint_positions);
std::vector<math::Vec3> JointPositions(const gps::SpdPose& pose);

// The capsule body as spheres along each bone: every joint with a radius, and three points
// between it and its parent with the radius tapering between theirs. Written into `centres`
// and `radii` (cleared first).
void BodySpheres(std::span<const math::Vec3> joint_positions, std::vector<math::Vec3>* centres, std::vector<float>* radii);

class GoalPoseJudge {
 public:
  // `front`: the seat's front direction in the world (the sitter faces it); floor at y = floor.
  static Status Create(const TriangleMesh& seat, const math::Vec3& front, float floor, std::unique_ptr<GoalPoseJudge>* out);
  GoalPoseMetrics Measure(const gps::SpdPose& pose) const;

 private:
  GoalPoseJudge() = default;
  TriangleMesh mesh_;
  std::unique_ptr<WindingNumberTree> winding_;
  math::Vec3 front_;
  float floor_ = 0.0f;
};

}  // namespace roam::sdk
