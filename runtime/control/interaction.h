// The high-level mode (docs/animation.md §5): walk to the object, turn, sit or lie down,
// later stand up. It writes the low-level Control (and goal) each frame from the character's
// state, the way a host script would, and reports the events it passes.
//   sit: the walking target is 0.3 m in front of the goal's feet along its torso normal;
//   lie: a ray from the goal hip along the foot-to-foot vector finds the side the object is
//        on, and the character approaches from the other side.
#pragma once
#include <array>
#include <span>

#include "control/character_state.h"

namespace roam::control {

enum class InteractionPhase { kNone, kApproach, kTurn, kSettle, kHolding, kStandUp };

enum Event : uint32_t {
  kEventReachedApproach = 1u << 0,
  kEventSeated = 1u << 1,
  kEventLying = 1u << 2,
  kEventStoodUp = 1u << 3,
};

inline constexpr int kMaxWaypoints = 64;
inline constexpr float kApproachOffset = 0.30f;      // m in front of the goal feet (sit)
inline constexpr float kLieApproachOffset = 0.55f;   // m beside the goal hips (lie)

struct Interaction {
  InteractionPhase phase = InteractionPhase::kNone;
  Goal goal;                       // set as the character settles
  Vec3 approach = Vec3::Zero();    // walking target, floor
  Vec3 approach_facing = Vec3::UnitZ();
  std::array<Vec3, kMaxWaypoints> waypoints{};  // the path to `approach` (last == approach)
  int waypoint_count = 0;
  int next_waypoint = 0;
  float standing_hip_height = 0.9f;
  int settled_frames = 0;
};

// The approach point and facing of a goal. `object_points` (world) decides the lying side;
// it may be empty (then the side away from the object centre is unknown: +normal is used).
void ApproachFor(const Goal& goal, std::span<const Vec3> object_points, Vec3* point, Vec3* facing);

// Starts an interaction; `path` (may be empty) is the way to the approach point, ending
// anywhere near it; a straight line is used when empty.
void BeginInteraction(const Goal& goal, std::span<const Vec3> object_points, std::span<const Vec3> path,
                      const CharacterState& state, Interaction* interaction);

// Leaves the seat: the goal is dropped and the character rises to standing.
void BeginStandUp(Interaction* interaction);

// One frame: writes state->control and state->goal, returns the events of this frame.
uint32_t UpdateInteraction(Interaction* interaction, CharacterState* state);

}  // namespace roam::control
