// Animated characters through the public C ABI only (libroam): walking up to a chair and
// sitting from many starts, events, interpolation, bad input, no NaN under random control,
// no heap allocation per roam_step, and a batch of 64 stepping exactly as each alone.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "roam.h"
#include "test_paths.h"

namespace {

const std::string kBundle = std::string(ROAM_SDK_DIR) + "/models/roam_default.roam";
const std::string kChair = std::string(ROAM_TEST_DATA_DIR) + "/seats/chair_910000.obj";
constexpr float kDt = 1.0f / ROAM_RUNTIME_FPS;
constexpr int kJoints = ROAM_CANONICAL_JOINT_COUNT;
constexpr int kLeftFoot = 19, kRightFoot = 24;  // docs/skeleton.md
constexpr double kSkateBound = 0.25;  // m/s, set above the measured 0.18 (docs/animation.md §4)

roam_context* Create(uint32_t max_characters = 0) {
  roam_context_desc desc = roam_context_desc_default();
  desc.bundle_path = kBundle.c_str();
  desc.max_characters = max_characters;
  roam_context* ctx = nullptr;
  REQUIRE(roam_context_create(&desc, &ctx) == ROAM_OK);
  return ctx;
}

// One sitting goal on the test chair (solved once, shared by the tests).
struct ChairGoal {
  roam_context* ctx = nullptr;
  roam_object object{};
  roam_goal_result goal = roam_goal_result_default();
};

ChairGoal SolveChair(roam_context* ctx) {
  ChairGoal g;
  g.ctx = ctx;
  roam_object_desc desc = roam_object_desc_default();
  desc.mesh_path = kChair.c_str();
  REQUIRE(roam_object_create(ctx, &desc, &g.object) == ROAM_OK);
  roam_goal_desc goal = roam_goal_desc_default();
  goal.object = g.object;
  roam_goal_ticket ticket{};
  REQUIRE(roam_goal_submit(ctx, &goal, &ticket) == ROAM_OK);
  REQUIRE(roam_goal_wait(ctx, ticket, 120000, &g.goal) == ROAM_OK);
  roam_goal_release(ctx, ticket);
  return g;
}

roam_character Spawn(roam_context* ctx, float x, float z, float yaw, roam_character_event_callback events = nullptr, void* user = nullptr) {
  roam_character_desc desc = roam_character_desc_default();
  desc.position[0] = x, desc.position[2] = z;
  desc.yaw = yaw;
  desc.event_callback = events;
  desc.user_data = user;
  roam_character c{};
  const roam_result r = roam_character_create(ctx, &desc, &c);
  INFO(roam_context_last_error(ctx));
  REQUIRE(r == ROAM_OK);
  return c;
}

struct Pose {
  std::vector<float> positions = std::vector<float>(kJoints * 3), rotations = std::vector<float>(kJoints * 4);
  roam_pose view = roam_pose_default();
  Pose() {
    view.joint_capacity = kJoints;
    view.model_positions = positions.data();
    view.local_rotations = rotations.data();
  }
};

float HipError(const Pose& p, const roam_goal_result& goal) {
  float s = 0.0f;
  for (int i = 0; i < 3; ++i) s += std::pow(p.view.root_translation[i] - goal.world_positions[0][i], 2.0f);
  return std::sqrt(s);
}

struct EventLog {
  int seated_frame = -1, approach_frame = -1;
};
void OnEvent(roam_character, roam_character_event_type type, uint64_t frame, void* user) {
  auto* log = static_cast<EventLog*>(user);
  if (type == ROAM_EVENT_SEATED && log->seated_frame < 0) log->seated_frame = static_cast<int>(frame);
  if (type == ROAM_EVENT_REACHED_APPROACH && log->approach_frame < 0) log->approach_frame = static_cast<int>(frame);
}

}  // namespace

TEST_CASE("characters: walk up to the chair and sit from 2-4 m and -30..30 degrees, within 300 frames") {
  roam_context* ctx = Create();
  const ChairGoal chair = SolveChair(ctx);
  // The chair faces +Z; starts on the arc in front of it, facing the chair +- 30 degrees.
  std::mt19937 rng(5);
  double skate_sum = 0.0;
  long skate_frames = 0;
  std::uniform_real_distribution<float> distance(2.0f, 4.0f), angle(-30.0f, 30.0f), side(-40.0f, 40.0f);
  for (int trial = 0; trial < 8; ++trial) {
    const float d = distance(rng), a = side(rng) * 3.14159265f / 180.0f, off = angle(rng) * 3.14159265f / 180.0f;
    const float x = d * std::sin(a), z = d * std::cos(a);
    EventLog log;
    const roam_character c = Spawn(ctx, x, z, std::atan2(-x, -z) + off, OnEvent, &log);
    roam_interact_desc interact = roam_interact_desc_default();
    interact.goal = &chair.goal;
    interact.object = chair.object;
    REQUIRE(roam_character_interact(ctx, c, &interact) == ROAM_OK);
    Pose pose;
    float previous[2][3] = {};
    for (int f = 0; f < 300; ++f) {
      REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
      REQUIRE(roam_character_get_pose(ctx, c, &pose.view) == ROAM_OK);
      roam_character_state state = roam_character_state_default();
      REQUIRE(roam_character_get_state(ctx, c, &state) == ROAM_OK);
      for (int side = 0; side < 2; ++side) {
        const float* ankle = &pose.positions[3 * (side == 0 ? kLeftFoot : kRightFoot)];
        if (f > 0 && state.foot_contacts[side] > 0.5f) {
          skate_sum += std::hypot(ankle[0] - previous[side][0], ankle[2] - previous[side][2]) * ROAM_RUNTIME_FPS;
          ++skate_frames;
        }
        for (int i = 0; i < 3; ++i) previous[side][i] = ankle[i];
      }
    }
    const float error = HipError(pose, chair.goal);
    MESSAGE("start " << d << " m at " << a * 180 / 3.14159265f << " deg, facing off by " << off * 180 / 3.14159265f << " deg: approach at frame "
                     << log.approach_frame << ", seated at " << log.seated_frame << ", hip error " << 100 * error << " cm");
    CHECK(log.seated_frame >= 0);
    CHECK(log.seated_frame < 300);
    CHECK(error <= 0.05f);
    roam_character_state state = roam_character_state_default();
    REQUIRE(roam_character_get_state(ctx, c, &state) == ROAM_OK);
    CHECK(state.mode == ROAM_CHARACTER_HOLDING);
    REQUIRE(roam_character_destroy(ctx, c) == ROAM_OK);
  }
  // Foot skating: the horizontal speed of an ankle while the network says it is in contact.
  const double skate = skate_sum / std::max(1L, skate_frames);
  MESSAGE("foot skate while in contact: " << 100 * skate << " cm/s mean over " << skate_frames << " foot-frames");
  CHECK(skate < kSkateBound);
  roam_context_destroy(ctx);
}

TEST_CASE("characters: bad input is refused with a message, never a crash") {
  roam_context* ctx = Create(2);
  roam_character_desc desc = roam_character_desc_default();
  roam_character c{};
  desc.struct_size = 4;
  CHECK(roam_character_create(ctx, &desc, &c) == ROAM_ERROR_STRUCT_SIZE);
  desc = roam_character_desc_default();
  desc.yaw = NAN;
  CHECK(roam_character_create(ctx, &desc, &c) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(roam_context_last_error(ctx)).find("finite") != std::string::npos);
  desc.yaw = 0.0f;
  roam_character a{}, b{};
  REQUIRE(roam_character_create(ctx, &desc, &a) == ROAM_OK);
  REQUIRE(roam_character_create(ctx, &desc, &b) == ROAM_OK);
  CHECK(roam_character_create(ctx, &desc, &c) == ROAM_ERROR_CAPACITY);
  roam_character_control control = roam_character_control_default();
  control.speed = 10.0f;
  CHECK(roam_character_set_control(ctx, a, &control) == ROAM_ERROR_INVALID_ARGUMENT);
  control.speed = 1.0f;
  control.move_direction[0] = NAN;
  CHECK(roam_character_set_control(ctx, a, &control) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(roam_character_stand_up(ctx, a) == ROAM_ERROR_INVALID_ARGUMENT);  // not seated
  roam_goal_result failed = roam_goal_result_default();
  failed.status = ROAM_ERROR_CANCELLED;
  CHECK(roam_character_set_goal(ctx, a, &failed) == ROAM_ERROR_INVALID_ARGUMENT);
  roam_interact_desc interact = roam_interact_desc_default();
  CHECK(roam_character_interact(ctx, a, &interact) == ROAM_ERROR_INVALID_ARGUMENT);  // no goal
  CHECK(roam_step(ctx, 0.0f) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(roam_step(ctx, NAN) == ROAM_ERROR_INVALID_ARGUMENT);
  Pose small;
  small.view.joint_capacity = 3;
  CHECK(roam_character_get_pose(ctx, a, &small.view) == ROAM_ERROR_BUFFER_TOO_SMALL);
  REQUIRE(roam_character_destroy(ctx, a) == ROAM_OK);
  CHECK(roam_character_destroy(ctx, a) == ROAM_ERROR_INVALID_HANDLE);  // stale
  CHECK(roam_character_set_control(ctx, a, &control) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(roam_character_get_pose(ctx, roam_character{0}, &small.view) == ROAM_ERROR_INVALID_HANDLE);
  roam_context_destroy(ctx);

  // Without a bundle there is no network: a clear UNSUPPORTED.
  roam_context_desc bare = roam_context_desc_default();
  roam_context* none = nullptr;
  REQUIRE(roam_context_create(&bare, &none) == ROAM_OK);
  CHECK(roam_character_create(none, &desc, &c) == ROAM_ERROR_UNSUPPORTED);
  roam_context_destroy(none);
}

TEST_CASE("characters: 10 000 frames of random control stay finite, with no heap allocation per roam_step") {
  roam_context* ctx = Create(4);
  std::vector<roam_character> cs;
  for (int i = 0; i < 4; ++i) cs.push_back(Spawn(ctx, 2.0f * i, 0.0f, 0.0f));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), speed(0.0f, 3.0f), dt(0.004f, 0.1f);
  Pose pose;
  long allocations = 0;
  bool finite = true;
  float highest = 0.0f;
  for (int f = 0; f < 10000; ++f) {
    if (f % 45 == 0) {
      for (roam_character c : cs) {
        roam_character_control control = roam_character_control_default();
        control.move_direction[0] = u(rng), control.move_direction[2] = u(rng);
        control.facing[0] = u(rng), control.facing[2] = u(rng);
        control.speed = speed(rng);
        REQUIRE(roam_character_set_control(ctx, c, &control) == ROAM_OK);
      }
    }
    const float step = f % 3 == 0 ? dt(rng) : kDt;  // odd host rates exercise interpolation
    if (f < 100) {
      REQUIRE(roam_step(ctx, step) == ROAM_OK);
    } else {
      allocations += roam::test::CountAllocations([&] { REQUIRE(roam_step(ctx, step) == ROAM_OK); });
    }
    for (roam_character c : cs) {
      REQUIRE(roam_character_get_pose(ctx, c, &pose.view) == ROAM_OK);
      for (float v : pose.positions) finite = finite && std::isfinite(v);
      for (float v : pose.rotations) finite = finite && std::isfinite(v);
      highest = std::max(highest, pose.view.root_translation[1]);
    }
  }
  CHECK(finite);
  MESSAGE("highest hips over the run: " << highest << " m");
  CHECK(highest < 1.5f);  // the body stays a body: hips never fly off
  if (roam::test::kAllocationCounting) CHECK(allocations == 0);
  roam_context_destroy(ctx);
}

TEST_CASE("characters: 64 stepped together give the poses each gives alone") {
  const int n = 64;
  roam_context* together = Create(n);
  std::vector<roam_character> all;
  std::vector<std::pair<float, float>> starts;
  for (int i = 0; i < n; ++i) starts.push_back({0.5f * (i % 8), 0.5f * (i / 8)});
  for (int i = 0; i < n; ++i) all.push_back(Spawn(together, starts[i].first, starts[i].second, 0.1f * i));
  const auto control_of = [](int i) {
    roam_character_control c = roam_character_control_default();
    c.move_direction[0] = std::sin(0.3f * i), c.move_direction[2] = std::cos(0.3f * i);
    c.speed = 0.02f * i;
    c.facing[0] = c.move_direction[0], c.facing[2] = c.move_direction[2];
    return c;
  };
  for (int i = 0; i < n; ++i) {
    const roam_character_control c = control_of(i);
    REQUIRE(roam_character_set_control(together, all[i], &c) == ROAM_OK);
  }
  for (int f = 0; f < 60; ++f) REQUIRE(roam_step(together, kDt) == ROAM_OK);
  float worst = 0.0f;
  for (int i : {0, 17, 42, 63}) {
    roam_context* alone = Create(1);
    const roam_character c = Spawn(alone, starts[i].first, starts[i].second, 0.1f * i);
    const roam_character_control k = control_of(i);
    REQUIRE(roam_character_set_control(alone, c, &k) == ROAM_OK);
    for (int f = 0; f < 60; ++f) REQUIRE(roam_step(alone, kDt) == ROAM_OK);
    Pose a, b;
    REQUIRE(roam_character_get_pose(alone, c, &a.view) == ROAM_OK);
    REQUIRE(roam_character_get_pose(together, all[i], &b.view) == ROAM_OK);
    for (int k2 = 0; k2 < kJoints * 3; ++k2) worst = std::max(worst, std::abs(a.positions[k2] - b.positions[k2]));
    roam_context_destroy(alone);
  }
  MESSAGE("largest joint difference, batch of 64 vs alone, after 60 frames: " << worst << " m");
  // A batch runs the same arithmetic in another blocking of the products: one step agrees to
  // ~1e-6 (tests/unit/test_lnsm_network.cpp) and 60 autoregressive frames grow that to ~1e-4.
  CHECK(worst < 1e-3f);
  roam_context_destroy(together);
}

TEST_CASE("characters: a host rig (own names, extra joints, A-pose rest, 85 % size) follows the canonical pose") {
  roam_context* ctx = Create(2);
  roam_skeleton_info canon = roam_skeleton_info_default();
  REQUIRE(roam_get_skeleton(ctx, &canon) == ROAM_OK);
  // Host joints: a floor root, then every canonical joint (scaled, renamed), plus a twist
  // joint halfway down each forearm that the canonical skeleton lacks.
  std::vector<std::string> names = {"root"};
  std::vector<int32_t> parents = {-1}, map = {-1};
  std::vector<float> t = {0, 0, 0}, r = {0, 0, 0, 1};
  std::vector<int> host_of(kJoints);
  const float scale = 0.85f;
  for (int j = 0; j < kJoints; ++j) {
    const int p = canon.parents[j];
    const bool forearm_child = p >= 0 && (std::string(canon.names[p]) == "LeftForeArm" || std::string(canon.names[p]) == "RightForeArm");
    int parent = p < 0 ? 0 : host_of[p];
    float off[3] = {scale * canon.rest_offsets[j][0], scale * canon.rest_offsets[j][1], scale * canon.rest_offsets[j][2]};
    if (forearm_child) {  // the twist joint takes half the forearm
      names.push_back(std::string("twist_") + canon.names[p]);
      parents.push_back(parent);
      map.push_back(-1);
      t.insert(t.end(), {off[0] / 2, off[1] / 2, off[2] / 2});
      r.insert(r.end(), {0, 0, 0, 1});
      parent = static_cast<int>(names.size()) - 1;
      for (float& v : off) v /= 2;
    }
    host_of[j] = static_cast<int>(names.size());
    names.push_back(std::string("host_") + canon.names[j]);
    parents.push_back(parent);
    map.push_back(j);
    t.insert(t.end(), {off[0], off[1], off[2]});
    // A-pose rest: upper arms 40 degrees down (about the forward axis).
    const std::string n = canon.names[j];
    const float a = n == "LeftArm" ? -0.349f : n == "RightArm" ? 0.349f : 0.0f;
    r.insert(r.end(), {0, 0, std::sin(a), std::cos(a)});
  }
  std::vector<const char*> name_ptrs;
  for (const std::string& n : names) name_ptrs.push_back(n.c_str());
  roam_host_skeleton host{};
  host.joint_count = static_cast<uint32_t>(names.size());
  host.names = name_ptrs.data();
  host.parents = parents.data();
  host.rest_translations = t.data();
  host.rest_rotations = r.data();
  host.canonical_joints = map.data();

  roam_character_desc desc = roam_character_desc_default();
  desc.host_skeleton = &host;
  roam_character rigged{}, plain{};
  REQUIRE(roam_character_create(ctx, &desc, &rigged) == ROAM_OK);
  desc.host_skeleton = nullptr;
  REQUIRE(roam_character_create(ctx, &desc, &plain) == ROAM_OK);
  roam_character_control walk = roam_character_control_default();
  walk.move_direction[2] = 1.0f, walk.speed = 1.0f, walk.facing[2] = 1.0f;
  REQUIRE(roam_character_set_control(ctx, rigged, &walk) == ROAM_OK);
  REQUIRE(roam_character_set_control(ctx, plain, &walk) == ROAM_OK);
  std::vector<float> hp(host.joint_count * 3), hr(host.joint_count * 4);
  roam_pose hpose = roam_pose_default();
  hpose.joint_capacity = host.joint_count;
  hpose.model_positions = hp.data();
  hpose.local_rotations = hr.data();
  Pose cpose;
  float worst = 0.0f;
  for (int f = 0; f < 90; ++f) {
    REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
    REQUIRE(roam_character_get_pose(ctx, rigged, &hpose) == ROAM_OK);
    REQUIRE(roam_character_get_pose(ctx, plain, &cpose.view) == ROAM_OK);
    CHECK(hpose.joint_count == host.joint_count);
    // Limb bones (a canonical joint to its only child) keep the canonical world direction.
    for (int j = 1; j < kJoints; ++j) {
      const int p = canon.parents[j];
      if (p <= 0 || std::string(canon.names[p]).find("Spine2") != std::string::npos) continue;
      const float* a = &hp[3 * host_of[p]];
      const float* b = &hp[3 * host_of[j]];
      const float* c = &cpose.positions[3 * p];
      const float* d = &cpose.positions[3 * j];
      const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {d[0] - c[0], d[1] - c[1], d[2] - c[2]};
      const float nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (nu < 1e-4f || nv < 1e-4f) continue;
      const float cosine = std::clamp((u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (nu * nv), -1.0f, 1.0f);
      worst = std::max(worst, std::acos(cosine) * 57.29578f);
    }
  }
  MESSAGE("host rig: worst limb direction difference over 90 frames of walking " << worst << " deg");
  CHECK(worst < 5.0f);
  // The smaller rig's hips are lower by its size.
  CHECK(hpose.model_positions[3 * host_of[0] + 1] == doctest::Approx(scale * cpose.view.root_translation[1]).epsilon(0.02));

  // Bad rigs are refused with a message.
  std::vector<int32_t> bad_parents = parents;
  bad_parents[3] = 7;  // a parent after its child
  host.parents = bad_parents.data();
  desc.host_skeleton = &host;
  roam_character c{};
  CHECK(roam_character_create(ctx, &desc, &c) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(roam_context_last_error(ctx)).find("parent") != std::string::npos);
  host.parents = parents.data();
  host.canonical_joints = nullptr;  // names "host_*" match no shipped map
  CHECK(roam_character_create(ctx, &desc, &c) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(roam_context_last_error(ctx)).find("canonical_joints") != std::string::npos);
  roam_context_destroy(ctx);
}

namespace {
struct CallbackLog {
  int poses = 0;
  uint32_t joints = 0;
  bool finite = true;
  std::vector<roam_character_event_type> events;
};
void OnPose(roam_character, const roam_pose* pose, void* user) {
  auto* log = static_cast<CallbackLog*>(user);
  ++log->poses;
  log->joints = pose->joint_count;
  for (uint32_t i = 0; i < 3 * pose->joint_count; ++i) log->finite = log->finite && std::isfinite(pose->model_positions[i]);
}
void OnAnyEvent(roam_character, roam_character_event_type type, uint64_t, void* user) {
  static_cast<CallbackLog*>(user)->events.push_back(type);
}
}  // namespace

TEST_CASE("characters: sit, stand up again, and every callback and event on the way") {
  roam_context* ctx = Create();
  const ChairGoal chair = SolveChair(ctx);
  CallbackLog log;
  roam_character_desc desc = roam_character_desc_default();
  desc.position[2] = 3.0f;
  desc.yaw = 3.14159265f;
  desc.pose_callback = OnPose;
  desc.event_callback = OnAnyEvent;
  desc.user_data = &log;
  roam_character c{};
  REQUIRE(roam_character_create(ctx, &desc, &c) == ROAM_OK);
  roam_interact_desc interact = roam_interact_desc_default();
  interact.goal = &chair.goal;
  REQUIRE(roam_character_interact(ctx, c, &interact) == ROAM_OK);
  int calls = 0;
  for (; calls < 300 && log.events.size() < 2; ++calls) REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
  REQUIRE(log.events.size() == 2);
  CHECK(log.events[0] == ROAM_EVENT_REACHED_APPROACH);
  CHECK(log.events[1] == ROAM_EVENT_SEATED);
  CHECK(log.poses == calls);  // one pose callback per roam_step
  CHECK(log.joints == static_cast<uint32_t>(kJoints));
  CHECK(log.finite);
  REQUIRE(roam_character_stand_up(ctx, c) == ROAM_OK);
  roam_character_state state = roam_character_state_default();
  int stood = -1;
  for (int f = 0; f < 300 && stood < 0; ++f) {
    REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
    if (log.events.back() == ROAM_EVENT_STOOD_UP) stood = f;
  }
  REQUIRE(roam_character_get_state(ctx, c, &state) == ROAM_OK);
  MESSAGE("seated after " << calls << " steps; stood up " << stood << " frames after roam_character_stand_up, hips at " << state.hips[1] << " m");
  CHECK(stood >= 0);
  CHECK(state.mode == ROAM_CHARACTER_CONTROLLED);
  CHECK(state.hips[1] > 0.8f);
  roam_context_destroy(ctx);
}

TEST_CASE("characters: any host dt gives the network's frames, interpolated in between") {
  roam_context* a = Create(1);
  roam_context* b = Create(1);
  const roam_character ca = Spawn(a, 0.0f, 0.0f, 0.0f), cb = Spawn(b, 0.0f, 0.0f, 0.0f);
  roam_character_control walk = roam_character_control_default();
  walk.move_direction[2] = 1.0f, walk.speed = 1.2f, walk.facing[2] = 1.0f;
  REQUIRE(roam_character_set_control(a, ca, &walk) == ROAM_OK);
  REQUIRE(roam_character_set_control(b, cb, &walk) == ROAM_OK);
  Pose pa0, pa1, pb;
  float worst_even = 0.0f, worst_mid = 0.0f;
  for (int f = 0; f < 45; ++f) {
    REQUIRE(roam_character_get_pose(a, ca, &pa0.view) == ROAM_OK);
    REQUIRE(roam_step(a, kDt) == ROAM_OK);  // a: 30 Hz
    REQUIRE(roam_character_get_pose(a, ca, &pa1.view) == ROAM_OK);
    REQUIRE(roam_step(b, kDt / 2) == ROAM_OK);  // b: 60 Hz, half a frame
    REQUIRE(roam_character_get_pose(b, cb, &pb.view) == ROAM_OK);
    if (f > 0)  // b is half way from a's previous frame to... its own previous: the midpoint of a's last two frames
      for (int i = 0; i < kJoints * 3; ++i) worst_mid = std::max(worst_mid, std::abs(pb.positions[i] - 0.5f * (pa0.positions[i] + pa1.positions[i])));
    REQUIRE(roam_step(b, kDt / 2) == ROAM_OK);
    REQUIRE(roam_character_get_pose(b, cb, &pb.view) == ROAM_OK);
    for (int i = 0; i < kJoints * 3; ++i) worst_even = std::max(worst_even, std::abs(pb.positions[i] - pa1.positions[i]));
  }
  MESSAGE("60 Hz host vs 30 Hz host: whole frames differ by " << worst_even << " m, half frames from the midpoint by " << worst_mid << " m");
  CHECK(worst_even < 1e-5f);
  CHECK(worst_mid < 1e-5f);
  roam_context_destroy(a);
  roam_context_destroy(b);
}

TEST_CASE("characters: with an occupancy map the walk goes around a blocked strip") {
  roam_context* ctx = Create(2);
  const ChairGoal chair = SolveChair(ctx);
  // 6 x 6 m at 10 cm; a wall 1.6 m wide at z = 1.4 between the start (0, 3) and the chair.
  std::vector<uint8_t> cells(60 * 60, 0);
  for (int i = 22; i < 38; ++i) cells[(14 + 30) * 60 + i] = 1;  // x -0.8 .. 0.8
  roam_occupancy_map map{};
  map.origin_x = -3.0f, map.origin_z = -3.0f, map.cell_size = 0.1f, map.width = 60, map.depth = 60;
  map.cells = cells.data();
  const roam_character c = Spawn(ctx, 0.0f, 3.0f, 3.14159265f);
  roam_interact_desc interact = roam_interact_desc_default();
  interact.goal = &chair.goal;
  interact.map = &map;
  REQUIRE(roam_character_interact(ctx, c, &interact) == ROAM_OK);
  float closest = 1e9f;
  roam_character_state state = roam_character_state_default();
  for (int f = 0; f < 400; ++f) {
    REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
    REQUIRE(roam_character_get_state(ctx, c, &state) == ROAM_OK);
    const float x = state.root_position[0], z = state.root_position[2];
    if (std::abs(z - 1.45f) < 0.1f) closest = std::min(closest, std::abs(x));  // crossing the wall's line
  }
  MESSAGE("crossed the wall's line at |x| >= " << closest << " m (wall half-width 0.8 m); final mode " << state.mode);
  CHECK(closest > 0.8f);
  CHECK(state.mode == ROAM_CHARACTER_HOLDING);
  // A map with no way through (the wall across the whole room) is refused for a new walker.
  for (int i = 0; i < 60; ++i) cells[(14 + 30) * 60 + i] = 1;
  const roam_character walker = Spawn(ctx, 0.0f, 3.0f, 3.14159265f);
  CHECK(roam_character_interact(ctx, walker, &interact) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(roam_context_last_error(ctx)).find("no free path") != std::string::npos);
  map.cell_size = 0.0f;
  CHECK(roam_character_interact(ctx, walker, &interact) == ROAM_ERROR_INVALID_ARGUMENT);
  roam_context_destroy(ctx);
}

TEST_CASE("characters: standing still for 30 s stays standing, on the floor, where it was") {
  roam_context* ctx = Create(1);
  const roam_character c = Spawn(ctx, 1.0f, -2.0f, 0.5f);
  Pose pose;
  float lowest_hips = 1e9f, drift = 0.0f, worst_sole = 0.0f;
  for (int f = 0; f < 900; ++f) {
    REQUIRE(roam_step(ctx, kDt) == ROAM_OK);
    REQUIRE(roam_character_get_pose(ctx, c, &pose.view) == ROAM_OK);
    lowest_hips = std::min(lowest_hips, pose.view.root_translation[1]);
    drift = std::max(drift, std::hypot(pose.view.root_translation[0] - 1.0f, pose.view.root_translation[2] + 2.0f));
    // The lower sole: ankle minus its 8 cm rest height, or a toe joint, whichever is lowest.
    float sole = 1e9f;
    for (int ankle : {kLeftFoot, kRightFoot})
      sole = std::min({sole, pose.positions[3 * ankle + 1] - 0.08f, pose.positions[3 * (ankle + 1) + 1], pose.positions[3 * (ankle + 2) + 1]});
    if (f > 60) worst_sole = std::max(worst_sole, std::abs(sole));
  }
  MESSAGE("30 s idle: hips never below " << lowest_hips << " m, drifted at most " << drift << " m, lower sole within " << worst_sole << " m of the floor");
  CHECK(lowest_hips > 0.85f);
  CHECK(drift < 0.25f);
  CHECK(worst_sole < 0.05f);
  roam_context_destroy(ctx);
}
