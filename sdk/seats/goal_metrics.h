// How plausible a goal pose is on its seat, measured against the seat's triangle mesh (a
// procedural seat's ToMesh() or a real OBJ): the figures of the goal-pose tests and of the
// report over the 36 shared seats (docs/gps.md "Report").
#pragma once
#include <memory>
#include <span>

#include "geometry/mesh.h"
#include "gps/spd_energy.h"
#include "seats/winding_number.h"

namespace roam::sdk {

struct GoalPoseMetrics {
  float hip_clearance = 0.0f;   // hips to the first surface straight below (metres; +inf: none)
  int points_inside = 0;        // skeleton points inside the seat
  float max_penetration = 0.0f; // deepest of them, metres
  float lowest_foot = 0.0f;     // lowest sole point (toe base, ankle − ankle height) above the floor
  float facing_cos = 0.0f;      // pelvis forward · the seat's front (both horizontal)
  float torso_up = 0.0f;        // the hips→neck direction's vertical part: 1 upright, 0 folded flat
};

// The skeleton points checked for penetration: every joint except the three tips of the
// head and hands (fingertips may rest on a surface), and the midpoint of every bone.
std::vector<math::Vec3> SkeletonCheckPoints(std::span<const math::Vec3> joint_positions);
std::vector<math::Vec3> JointPositions(const gps::SpdPose& pose);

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
