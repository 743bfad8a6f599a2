// Animated characters through the C ABI: creation, low- and high-level control, stepping at
// the network's rate with interpolation for any host dt, callbacks and pose reads.
#include <algorithm>
#include <cmath>

#include "capi/context.h"
#include "control/path_grid.h"
#include "control/pose_fit.h"
#include "control/trajectory.h"

namespace roam::capi {
namespace {

using math::Quat;
using math::Vec3;

constexpr int kMaxFramesPerStep = 8;
constexpr float kFrameSeconds = 1.0f / ROAM_RUNTIME_FPS;

bool Finite3(const float v[3]) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

roam_result NoAnimation(roam_context* ctx, const char* function) {
  if (!ctx->animation && !ctx->ndf) return NoModels(ctx, function);
  return ctx->Fail(ROAM_ERROR_UNSUPPORTED, ROAM_LOG_ITEM_GENERIC,
                   std::string(function) + ": the bundle has no motion network (model kind \"lnsm\")");
}

// Guarded() plus the handle check every per-character function starts with.
template <typename Body>
roam_result WithCharacter(roam_context* ctx, const char* function, roam_character character, Body&& body) {
  return Guarded(ctx, function, [&]() -> roam_result {
    StoredCharacter* c = ctx->characters.Get(character.id);
    if (c == nullptr) return StaleHandle(ctx, "roam_character", character.id);
    return body(c);
  });
}

// A goal result as the runtime's goal: world joints and the action.
roam_result GoalFromResult(roam_context* ctx, const roam_goal_result* r, control::Goal* goal) {
  if (roam_result e = CheckStruct(ctx, r, r ? r->struct_size : 0, sizeof(roam_goal_result), "goal"); e) return e;
  if (r->status != ROAM_OK) return Invalid(ctx, "goal: the result did not succeed (status " + std::to_string(r->status) + ")");
  if (r->joint_count != kCanonicalJointCount || (r->action != ROAM_ACTION_SIT && r->action != ROAM_ACTION_LIE))
    return Invalid(ctx, "goal: not a finished goal result of this library (joint_count or action)");
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const float* p = r->world_positions[j];
    const float* q = r->world_rotations[j];
    if (!Finite3(p) || !std::isfinite(q[0] + q[1] + q[2] + q[3])) return Invalid(ctx, "goal: a joint is not finite");
    goal->positions[j] = Vec3(p[0], p[1], p[2]);
    goal->rotations[j] = Quat(q[3], q[0], q[1], q[2]).normalized();
  }
  goal->action = r->action == ROAM_ACTION_LIE ? lnsm::kLie : lnsm::kSit;
  goal->active = true;
  return ROAM_OK;
}

void Show(StoredCharacter* c, float alpha) {
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    c->shown_positions[j] = c->previous_positions[j] + alpha * (c->state.positions[j] - c->previous_positions[j]);
    c->shown_rotations[j] = c->previous_rotations[j].slerp(alpha, c->state.rotations[j]).normalized();
  }
  if (HostCharacter* h = c->host.get()) {
    const Vec3 offset = h->previous_offset + alpha * (h->root.offset - h->previous_offset);
    const Vec3 hips = HostRootMotion::Place(c->shown_positions[kHips], offset, h->rig.Scale());
    h->rig.Retarget(c->shown_rotations, c->shown_positions, hips, h->local, h->world, h->positions);
  }
}

// Copies local rotations and model positions (one per joint) into a caller pose.
void WritePose(std::span<const Quat> local, std::span<const Vec3> positions, roam_pose* pose) {
  const uint32_t n = static_cast<uint32_t>(positions.size());
  pose->joint_count = n;
  for (int i = 0; i < 3; ++i) pose->root_translation[i] = positions[0][i];
  for (uint32_t j = 0; j < n && j < pose->joint_capacity; ++j) {
    if (pose->local_rotations) {
      float* q = pose->local_rotations + 4 * j;
      q[0] = local[j].x(), q[1] = local[j].y(), q[2] = local[j].z(), q[3] = local[j].w();
    }
    if (pose->model_positions) {
      for (int i = 0; i < 3; ++i) pose->model_positions[3 * j + i] = positions[j][i];
    }
  }
}

// The pose the host sees: on its rig when it has one, else on the canonical skeleton.
void FillPose(const StoredCharacter& c, roam_pose* pose) {
  if (c.host) {
    WritePose(c.host->local, c.host->positions, pose);
    return;
  }
  std::array<Quat, kCanonicalJointCount> local;
  control::LocalFromWorld(c.shown_rotations, local);
  WritePose(local, c.shown_positions, pose);
}

void FireEvents(StoredCharacter* c, uint32_t events) {
  if (!c->event_callback || events == 0) return;
  const roam_character handle{c->id};
  const std::pair<uint32_t, roam_character_event_type> map[] = {{control::kEventReachedApproach, ROAM_EVENT_REACHED_APPROACH},
                                                                 {control::kEventSeated, ROAM_EVENT_SEATED},
                                                                 {control::kEventLying, ROAM_EVENT_LYING},
                                                                 {control::kEventStoodUp, ROAM_EVENT_STOOD_UP}};
  for (const auto& [bit, type] : map)
    if (events & bit) c->event_callback(handle, type, c->state.frame, c->user_data);
}

roam_character_mode ModeOf(const StoredCharacter& c) {
  if (!c.interacting) return ROAM_CHARACTER_CONTROLLED;
  switch (c.interaction.phase) {
    case control::InteractionPhase::kApproach: return ROAM_CHARACTER_APPROACHING;
    case control::InteractionPhase::kTurn: return ROAM_CHARACTER_TURNING;
    case control::InteractionPhase::kSettle: return ROAM_CHARACTER_SETTLING;
    case control::InteractionPhase::kHolding: return ROAM_CHARACTER_HOLDING;
    case control::InteractionPhase::kStandUp: return ROAM_CHARACTER_STANDING_UP;
    case control::InteractionPhase::kNone: break;
  }
  return ROAM_CHARACTER_CONTROLLED;
}

// One network frame for every character.
bool StepFrame(roam_context* ctx) {
  Animation& a = *ctx->animation;
  a.batch.clear();
  a.batch_owners.clear();
  ctx->characters.ForEach([&](StoredCharacter& c) {
    c.previous_positions = c.state.positions;
    c.previous_rotations = c.state.rotations;
    if (c.host) c.host->previous_offset = c.host->root.offset;
    a.batch.push_back(&c.state);  // capacity reserved for every slot: no allocation
    a.batch_owners.push_back(&c);
  });
  if (a.batch.empty()) return true;
  std::vector<uint32_t>& events = a.events;  // sized for every slot: no allocation
  for (size_t i = 0; i < a.batch_owners.size(); ++i) {
    StoredCharacter* c = a.batch_owners[i];
    events[i] = 0;
    if (c->interacting) {
      events[i] = control::UpdateInteraction(&c->interaction, &c->state);
      if (c->interaction.phase == control::InteractionPhase::kNone) c->interacting = false;
    }
  }
  control::CharacterStepJob job{&a.model, &a.buffers, a.batch, {}};
  const bool ok = job.Run();
  for (size_t i = 0; i < a.batch_owners.size(); ++i) {
    StoredCharacter* c = a.batch_owners[i];
    if (c->host) c->host->root.Advance(c->state.positions[kHips], c->host->rig.Scale(), c->state.blend_weight);
    FireEvents(c, events[i]);
  }
  return ok;
}

// Copies and checks the host's skeleton, builds its rig and buffers.
roam_result MakeHost(roam_context* ctx, const roam_host_skeleton& h, std::unique_ptr<HostCharacter>* out) {
  if (h.joint_count < 1 || h.joint_count > ROAM_MAX_HOST_JOINTS || h.parents == nullptr || h.rest_translations == nullptr)
    return Invalid(ctx, "roam_character_create: host_skeleton needs 1.." + std::to_string(ROAM_MAX_HOST_JOINTS) +
                            " joints, parents and rest_translations");
  if (h.names == nullptr && h.canonical_joints == nullptr)
    return Invalid(ctx, "roam_character_create: host_skeleton needs names or canonical_joints to map its joints");
  Skeleton skeleton;
  std::vector<Quat> rest;
  std::vector<int> canonical;
  for (uint32_t j = 0; j < h.joint_count; ++j) {
    const float* t = h.rest_translations + 3 * j;
    std::string name = h.names && h.names[j] ? h.names[j] : "joint" + std::to_string(j);
    skeleton.AddJoint(std::move(name), h.parents[j], Vec3(t[0], t[1], t[2]));
    if (h.rest_rotations) {
      const float* q = h.rest_rotations + 4 * j;
      rest.emplace_back(q[3], q[0], q[1], q[2]);
    }
    if (h.canonical_joints) canonical.push_back(h.canonical_joints[j]);
  }
  auto host = std::make_unique<HostCharacter>();
  if (Status s = HostRig::Create(skeleton, rest, canonical, &host->rig); !s.ok()) {
    return ctx->Fail(s.code, ROAM_LOG_ITEM_INVALID_ARGUMENT, "roam_character_create: " + s.message);
  }
  const size_t n = h.joint_count;
  host->local.assign(n, Quat::Identity());
  host->world.assign(n, Quat::Identity());
  host->positions.assign(n, Vec3::Zero());
  host->pose_rotations.assign(4 * n, 0.0f);
  host->pose_positions.assign(3 * n, 0.0f);
  *out = std::move(host);
  return ROAM_OK;
}

}  // namespace

Status PrepareAnimation(uint32_t max_characters, Animation* a) {
  ROAM_RETURN_IF_ERROR(a->buffers.Allocate(a->model, static_cast<int>(max_characters)));
  a->batch.reserve(max_characters);
  a->batch_owners.reserve(max_characters);
  a->events.assign(max_characters, 0);
  return Status::Ok();
}

}  // namespace roam::capi

using roam::capi::Guarded;
using roam::capi::Invalid;
using roam::capi::StoredCharacter;

extern "C" {

ROAM_API roam_result roam_character_create(roam_context* ctx, const roam_character_desc* desc, roam_character* out) {
  return Guarded(ctx, "roam_character_create", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_character_desc), "desc"); r) return r;
    if (out == nullptr) return Invalid(ctx, "roam_character_create: out_character is NULL");
    out->id = 0;
    if (!ctx->animation) return roam::capi::NoAnimation(ctx, "roam_character_create");
    if (!roam::capi::Finite3(desc->position) || !std::isfinite(desc->yaw)) return Invalid(ctx, "roam_character_create: position and yaw must be finite");
    std::unique_ptr<roam::capi::HostCharacter> host;
    if (desc->host_skeleton != nullptr) {
      if (roam_result r = roam::capi::MakeHost(ctx, *desc->host_skeleton, &host); r) return r;
    }
    const uint32_t id = ctx->characters.Insert(StoredCharacter{});
    if (id == 0) return ctx->Fail(ROAM_ERROR_CAPACITY, ROAM_LOG_ITEM_GENERIC, "roam_character_create: max_characters characters are alive");
    StoredCharacter* c = ctx->characters.Get(id);
    roam::lnsm::RootFrame root;
    root.position = roam::math::Vec3(desc->position[0], 0.0f, desc->position[2]);
    root.yaw = desc->yaw;
    roam::control::ResetCharacter(root, &c->state);
    c->state.control.facing = root.Facing();
    c->previous_positions = c->shown_positions = c->state.positions;
    c->previous_rotations = c->shown_rotations = c->state.rotations;
    c->host = std::move(host);
    if (c->host) {
      c->host->root.Advance(c->state.positions[roam::kHips], c->host->rig.Scale(), 0.0f);
      c->host->previous_offset = c->host->root.offset;
      roam::capi::Show(c, 0.0f);
    }
    c->pose_callback = desc->pose_callback;
    c->event_callback = desc->event_callback;
    c->user_data = desc->user_data;
    c->id = id;
    out->id = id;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_destroy(roam_context* ctx, roam_character character) {
  return Guarded(ctx, "roam_character_destroy", [&]() -> roam_result {
    if (!ctx->characters.Erase(character.id)) return roam::capi::StaleHandle(ctx, "roam_character", character.id);
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_set_control(roam_context* ctx, roam_character character, const roam_character_control* control) {
  return roam::capi::WithCharacter(ctx, "roam_character_set_control", character, [&](StoredCharacter* c) -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, control, control ? control->struct_size : 0, sizeof(roam_character_control), "control"); r) return r;
    if (!roam::capi::Finite3(control->move_direction) || !roam::capi::Finite3(control->facing) || !std::isfinite(control->speed) ||
        control->speed < 0.0f || control->speed > 3.0f)
      return Invalid(ctx, "roam_character_set_control: directions must be finite and speed within 0..3 m/s");
    if (control->action != 0 && control->action != ROAM_ACTION_SIT && control->action != ROAM_ACTION_LIE)
      return Invalid(ctx, "roam_character_set_control: action is not 0, ROAM_ACTION_SIT or ROAM_ACTION_LIE");
    roam::control::Control& k = c->state.control;
    k = roam::control::Control{};
    k.move_direction = roam::math::Vec3(control->move_direction[0], 0.0f, control->move_direction[2]);
    k.speed = control->speed;
    const roam::math::Vec3 facing(control->facing[0], 0.0f, control->facing[2]);
    k.facing = roam::control::FlatUnit(facing, c->state.root.Facing());
    k.action = control->action == ROAM_ACTION_SIT ? roam::lnsm::kSit : control->action == ROAM_ACTION_LIE ? roam::lnsm::kLie : roam::lnsm::kWalk;
    c->interacting = false;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_set_goal(roam_context* ctx, roam_character character, const roam_goal_result* goal) {
  return roam::capi::WithCharacter(ctx, "roam_character_set_goal", character, [&](StoredCharacter* c) -> roam_result {
    if (goal == nullptr) {
      c->state.goal.active = false;
      return ROAM_OK;
    }
    roam::control::Goal g;
    if (roam_result r = roam::capi::GoalFromResult(ctx, goal, &g); r) return r;
    c->state.goal = g;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_interact(roam_context* ctx, roam_character character, const roam_interact_desc* desc) {
  return roam::capi::WithCharacter(ctx, "roam_character_interact", character, [&](StoredCharacter* c) -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_interact_desc), "desc"); r) return r;
    roam::control::Goal goal;
    if (roam_result r = roam::capi::GoalFromResult(ctx, desc->goal, &goal); r) return r;
    std::span<const roam::math::Vec3> points;
    if (desc->object.id != 0) {
      auto* object = ctx->objects.Get(desc->object.id);
      if (object == nullptr) return roam::capi::StaleHandle(ctx, "roam_object", desc->object.id);
      points = (*object)->cloud;
    }
    std::vector<roam::math::Vec3> path;
    if (desc->map != nullptr) {
      roam::control::OccupancyGrid grid;
      const roam_occupancy_map& m = *desc->map;
      if (!(m.cell_size > 0.0f) || !std::isfinite(m.origin_x + m.origin_z + m.cell_size) || m.width < 1 || m.depth < 1 ||
          m.width > 1024 || m.depth > 1024 || m.cells == nullptr)
        return Invalid(ctx, "roam_character_interact: map needs cell_size > 0, 1..1024 cells a side and cells");
      grid.origin_x = m.origin_x, grid.origin_z = m.origin_z, grid.cell_size = m.cell_size;
      grid.width = static_cast<int>(m.width), grid.depth = static_cast<int>(m.depth);
      grid.cells = std::span<const uint8_t>(m.cells, static_cast<size_t>(m.width) * m.depth);
      roam::math::Vec3 approach, facing;
      roam::control::ApproachFor(goal, points, &approach, &facing);
      if (roam::Status s = roam::control::FindPath(grid, c->state.root.position, approach, &path); !s.ok())
        return ctx->Fail(s, ROAM_LOG_ITEM_INVALID_ARGUMENT);
    }
    roam::control::BeginInteraction(goal, points, path, c->state, &c->interaction);
    c->interacting = true;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_stand_up(roam_context* ctx, roam_character character) {
  return roam::capi::WithCharacter(ctx, "roam_character_stand_up", character, [&](StoredCharacter* c) -> roam_result {
    const auto phase = c->interaction.phase;
    if (!c->interacting || (phase != roam::control::InteractionPhase::kSettle && phase != roam::control::InteractionPhase::kHolding))
      return Invalid(ctx, "roam_character_stand_up: the character is not sitting or lying (call roam_character_interact first)");
    roam::control::BeginStandUp(&c->interaction);
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_get_state(roam_context* ctx, roam_character character, roam_character_state* out) {
  return roam::capi::WithCharacter(ctx, "roam_character_get_state", character, [&](StoredCharacter* c) -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, out, out ? out->struct_size : 0, sizeof(roam_character_state), "out_state"); r) return r;
    const roam::control::CharacterState& s = c->state;
    out->mode = roam::capi::ModeOf(*c);
    out->frame = s.frame;
    for (int i = 0; i < 3; ++i) out->root_position[i] = s.root.position[i], out->hips[i] = c->shown_positions[roam::kHips][i];
    out->root_yaw = s.root.yaw;
    out->foot_contacts[0] = s.contacts[0], out->foot_contacts[1] = s.contacts[1];
    out->blend_weight = s.blend_weight;
    out->goal_distance = s.goal.active ? s.goal_distance : 0.0f;
    for (int i = 0; i < 4; ++i) out->action_values[i] = s.actions[i];
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_step(roam_context* ctx, float dt) {
  return Guarded(ctx, "roam_step", [&]() -> roam_result {
    if (!(dt > 0.0f) || !(dt <= 1.0f)) return Invalid(ctx, "roam_step: dt must be in (0, 1] seconds");
    if (!ctx->animation) return ROAM_OK;  // nothing can be animated: nothing to do
    roam::capi::Animation& a = *ctx->animation;
    a.accumulator += dt;
    int frames = 0;
    while (a.accumulator >= roam::capi::kFrameSeconds && frames < roam::capi::kMaxFramesPerStep) {
      if (!roam::capi::StepFrame(ctx)) return ctx->Fail(ROAM_ERROR_INTERNAL, ROAM_LOG_ITEM_GENERIC, "roam_step: a network step failed");
      a.accumulator -= roam::capi::kFrameSeconds;
      ++frames;
    }
    if (a.accumulator >= roam::capi::kFrameSeconds) a.accumulator = std::fmod(a.accumulator, roam::capi::kFrameSeconds);
    const float alpha = a.accumulator / roam::capi::kFrameSeconds;
    ctx->characters.ForEach([&](StoredCharacter& c) {
      roam::capi::Show(&c, alpha);
      if (c.pose_callback) {
        roam_pose pose = roam_pose_default();
        pose.joint_capacity = c.host ? static_cast<uint32_t>(c.host->rig.JointCount()) : static_cast<uint32_t>(roam::kCanonicalJointCount);
        pose.local_rotations = c.host ? c.host->pose_rotations.data() : c.pose_rotations.data();
        pose.model_positions = c.host ? c.host->pose_positions.data() : c.pose_positions.data();
        roam::capi::FillPose(c, &pose);
        c.pose_callback(roam_character{c.id}, &pose, c.user_data);
      }
    });
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_character_get_pose(roam_context* ctx, roam_character character, roam_pose* out_pose) {
  return roam::capi::WithCharacter(ctx, "roam_character_get_pose", character, [&](StoredCharacter* c) -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, out_pose, out_pose ? out_pose->struct_size : 0, sizeof(roam_pose), "out_pose"); r) return r;
    const uint32_t joints = c->host ? static_cast<uint32_t>(c->host->rig.JointCount()) : static_cast<uint32_t>(roam::kCanonicalJointCount);
    if (out_pose->joint_capacity < joints)
      return ctx->Fail(ROAM_ERROR_BUFFER_TOO_SMALL, ROAM_LOG_ITEM_INVALID_ARGUMENT,
                       "roam_character_get_pose: joint_capacity is below " + std::to_string(joints) + " (the character's joints)");
    roam::capi::FillPose(*c, out_pose);
    return ROAM_OK;
  });
}

}  // extern "C"
