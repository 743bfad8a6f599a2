#include "control/interaction.h"

#include "control/trajectory.h"

#include <algorithm>
#include <cmath>

namespace roam::control {
namespace {

Vec3 Flat(const Vec3& v) { return Vec3(v.x(), 0.0f, v.z()); }


// Whether any object point lies within `radius` of the ray origin + t * dir, 0 < t < length.
bool RayHits(const Vec3& origin, const Vec3& dir, float length, float radius, std::span<const Vec3> points) {
  for (const Vec3& p : points) {
    const Vec3 d = p - origin;
    const float t = d.dot(dir);
    if (t > 0.0f && t < length && (d - t * dir).norm() < radius) return true;
  }
  return false;
}

constexpr float kWalkSpeed = 1.1f;       // m/s
constexpr float kArriveRadius = 0.25f;   // m: the approach point counts as reached
constexpr float kFacingTolerance = 0.87f;  // cos 30°: turned enough to settle

}  // namespace

void ApproachFor(const Goal& goal, std::span<const Vec3> object_points, Vec3* point, Vec3* facing) {
  const lnsm::RootFrame root = lnsm::RootFrameFromPose(goal.positions);
  const Vec3 normal = root.Facing();
  if (goal.action == lnsm::kLie) {
    const Vec3 hip = goal.positions[kHips];
    const Vec3 across = FlatUnit(goal.positions[kLeftFoot] - goal.positions[kRightFoot], Vec3::UnitX());
    // The object is on the side the ray hits; approach from the other.
    const bool hit_left = RayHits(hip, across, 1.0f, 0.08f, object_points);
    const Vec3 side = hit_left ? Vec3(-across) : across;
    *point = Flat(hip) + kLieApproachOffset * side;
    *facing = side;  // standing with its back to the sofa, as for sitting
    return;
  }
  const Vec3 feet = 0.5f * (Flat(goal.positions[kLeftFoot]) + Flat(goal.positions[kRightFoot]));
  *point = feet + kApproachOffset * normal;
  *facing = normal;
}

void BeginInteraction(const Goal& goal, std::span<const Vec3> object_points, std::span<const Vec3> path,
                      const CharacterState& state, Interaction* in) {
  *in = Interaction{};
  in->goal = goal;
  in->goal.active = true;
  ApproachFor(goal, object_points, &in->approach, &in->approach_facing);
  const int n = std::min<int>(static_cast<int>(path.size()), kMaxWaypoints - 1);
  for (int i = 0; i < n; ++i) in->waypoints[i] = Flat(path[i]);
  in->waypoints[n] = in->approach;
  in->waypoint_count = n + 1;
  in->standing_hip_height = std::max(0.5f, state.positions[kHips].y());
  in->phase = InteractionPhase::kApproach;
}

void BeginStandUp(Interaction* in) {
  if (in->phase == InteractionPhase::kSettle || in->phase == InteractionPhase::kHolding) in->phase = InteractionPhase::kStandUp;
}

uint32_t UpdateInteraction(Interaction* in, CharacterState* s) {
  uint32_t events = 0;
  Control& c = s->control;
  const Vec3 here = s->root.position;
  switch (in->phase) {
    case InteractionPhase::kNone:
      break;
    case InteractionPhase::kApproach: {
      s->goal.active = false;
      while (in->next_waypoint + 1 < in->waypoint_count && (Flat(in->waypoints[in->next_waypoint] - here)).norm() < 0.4f)
        ++in->next_waypoint;
      const Vec3 to = Flat(in->waypoints[in->next_waypoint] - here);
      const float remaining = (Flat(in->approach - here)).norm();
      const bool last = in->next_waypoint + 1 == in->waypoint_count;
      c.action = lnsm::kWalk;
      c.move_direction = FlatUnit(to, s->root.Facing());
      c.speed = kWalkSpeed;
      c.has_target = last;
      c.target = in->approach;
      // Walk facing the way and turn on the spot at the end: walking backward or sideways
      // into place (turning while walking) made the network wander.
      c.facing = c.move_direction;
      if (last && remaining < kArriveRadius) in->phase = InteractionPhase::kTurn;
      break;
    }
    case InteractionPhase::kTurn: {
      // Turn on the spot (small steps may drift it: the target holds it near the point).
      const float remaining = (Flat(in->approach - here)).norm();
      c.action = lnsm::kIdle;
      c.has_target = true;
      c.target = in->approach;
      c.speed = 0.3f;
      c.move_direction = FlatUnit(in->approach - here, in->approach_facing);
      c.facing = in->approach_facing;
      if (remaining > 2.5f * kArriveRadius) {
        in->phase = InteractionPhase::kApproach;  // pushed off: walk back
      } else if (s->root.Facing().dot(in->approach_facing) > kFacingTolerance) {
        events |= kEventReachedApproach;
        in->phase = InteractionPhase::kSettle;
      }
      break;
    }
    case InteractionPhase::kSettle: {
      s->goal = in->goal;
      const lnsm::RootFrame goal_root = lnsm::RootFrameFromPose(in->goal.positions);
      const Vec3 to = Flat(goal_root.position - here);
      c.action = in->goal.action;
      c.move_direction = FlatUnit(to, Vec3::Zero());
      c.speed = 0.6f;
      c.has_target = true;
      c.target = goal_root.position;
      c.facing = goal_root.Facing();
      // Settled: close to the goal pose and the blend nearly complete, for a few frames.
      in->settled_frames = s->goal_distance < 0.06f && s->blend_weight > 0.8f ? in->settled_frames + 1 : 0;
      if (in->settled_frames >= 5) {
        events |= in->goal.action == lnsm::kLie ? kEventLying : kEventSeated;
        in->phase = InteractionPhase::kHolding;
      }
      break;
    }
    case InteractionPhase::kHolding:
      s->goal = in->goal;
      c.speed = 0.0f;
      c.action = in->goal.action;
      break;
    case InteractionPhase::kStandUp: {
      s->goal.active = false;
      c.has_target = false;  // as in training: the goal is off while getting up
      c.action = lnsm::kIdle;
      c.speed = 0.0f;
      c.facing = in->approach_facing;
      if (s->positions[kHips].y() > 0.85f * in->standing_hip_height && s->actions[lnsm::kIdle] > 0.7f) {
        events |= kEventStoodUp;
        in->phase = InteractionPhase::kNone;
      }
      break;
    }
  }
  return events;
}

}  // namespace roam::control
