// The goal-pose service through the public C ABI only (libroam): objects, bad input, the
// asynchronous request life cycle (poll, wait, cancel, release, pump), bounded queue and
// ticket table, destruction with pending work, host reference pairs, determinism and the
// rigid-motion equivariance of the whole service.
#include <doctest/doctest.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "roam.h"
#include "test_paths.h"

namespace {

const std::string kBundle = std::string(ROAM_SDK_DIR) + "/models/roam_default.roam";
const std::string kChair = std::string(ROAM_TEST_DATA_DIR) + "/seats/chair_910000.obj";

roam_context* Create(uint32_t threads = 1, uint32_t max_pending = 0, uint32_t max_tickets = 0, const char* bundle = kBundle.c_str()) {
  roam_context_desc desc = roam_context_desc_default();
  desc.bundle_path = bundle;
  desc.worker_threads = threads;
  desc.max_pending_goals = max_pending;
  desc.max_goal_tickets = max_tickets;
  roam_context* ctx = nullptr;
  REQUIRE(roam_context_create(&desc, &ctx) == ROAM_OK);
  return ctx;
}

roam_object Chair(roam_context* ctx, float yaw = 0.0f, float tx = 0.0f, float ty = 0.0f, float tz = 0.0f) {
  roam_object_desc desc = roam_object_desc_default();
  desc.mesh_path = kChair.c_str();
  desc.yaw = yaw;
  desc.translation[0] = tx, desc.translation[1] = ty, desc.translation[2] = tz;
  roam_object object{};
  const roam_result r = roam_object_create(ctx, &desc, &object);
  INFO(roam_context_last_error(ctx));
  REQUIRE(r == ROAM_OK);
  return object;
}

roam_goal_ticket Submit(roam_context* ctx, roam_object object, uint32_t seed = 0, roam_goal_callback callback = nullptr,
                        void* user = nullptr, roam_seat_category category = ROAM_SEAT_CHAIR) {
  roam_goal_desc desc = roam_goal_desc_default();
  desc.object = object;
  desc.category = category;
  desc.seed = seed;
  desc.callback = callback;
  desc.user_data = user;
  roam_goal_ticket ticket{};
  const roam_result r = roam_goal_submit(ctx, &desc, &ticket);
  INFO(roam_context_last_error(ctx));
  REQUIRE(r == ROAM_OK);
  return ticket;
}

// A cloud on the unit grid of a box, n points (for the point-cloud path).
std::vector<float> BoxCloud(int n) {
  std::vector<float> xyz;
  for (int i = 0; i < n; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(n);
    xyz.insert(xyz.end(), {0.4f * std::cos(40.0f * t), 0.45f * t, 0.4f * std::sin(40.0f * t)});
  }
  return xyz;
}

TEST_CASE("goal ABI: without a bundle, object and goal functions are unsupported") {
  roam_context_desc desc = roam_context_desc_default();
  roam_context* ctx = nullptr;
  REQUIRE(roam_context_create(&desc, &ctx) == ROAM_OK);
  const std::vector<float> cloud = BoxCloud(200);
  roam_object_desc od = roam_object_desc_default();
  od.points = cloud.data();
  od.point_count = 200;
  roam_object object{};
  CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_UNSUPPORTED);
  CHECK(std::string(roam_context_last_error(ctx)).find("bundle_path") != std::string::npos);
  roam_goal_desc gd = roam_goal_desc_default();
  roam_goal_ticket ticket{};
  CHECK(roam_goal_submit(ctx, &gd, &ticket) == ROAM_ERROR_UNSUPPORTED);
  uint32_t fired = 7;
  CHECK(roam_pump(ctx, 0, &fired) == ROAM_OK);
  CHECK(fired == 0);
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: a missing or truncated bundle fails context creation") {
  roam_context_desc desc = roam_context_desc_default();
  roam_context* ctx = nullptr;
  const std::string missing = std::string(ROAM_TEST_OUTPUT_DIR) + "/no_such_bundle.roam";
  desc.bundle_path = missing.c_str();
  CHECK(roam_context_create(&desc, &ctx) == ROAM_ERROR_IO);
  CHECK(ctx == nullptr);
  // The first 4 KiB of the real bundle.
  std::FILE* in = std::fopen(kBundle.c_str(), "rb");
  REQUIRE(in != nullptr);
  std::vector<char> head(4096);
  REQUIRE(std::fread(head.data(), 1, head.size(), in) == head.size());
  std::fclose(in);
  const std::string truncated = std::string(ROAM_TEST_OUTPUT_DIR) + "/truncated_bundle.roam";
  std::FILE* out = std::fopen(truncated.c_str(), "wb");
  std::fwrite(head.data(), 1, head.size(), out);
  std::fclose(out);
  desc.bundle_path = truncated.c_str();
  CHECK(roam_context_create(&desc, &ctx) == ROAM_ERROR_PARSE);
  CHECK(ctx == nullptr);
}

TEST_CASE("goal ABI: invalid clouds and object descs get their documented results") {
  roam_context* ctx = Create();
  std::vector<float> cloud = BoxCloud(200);
  roam_object object{};
  roam_object_desc od = roam_object_desc_default();
  od.points = cloud.data();
  SUBCASE("empty") {
    od.point_count = 0;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
  }
  SUBCASE("fewer than 64 points") {
    od.point_count = 63;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(roam_context_last_error(ctx)).find("64..1000000") != std::string::npos);
  }
  SUBCASE("more than 10^6 points (refused before the buffer is read)") {
    od.point_count = ROAM_OBJECT_MAX_POINTS + 1;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
  }
  SUBCASE("a NaN coordinate") {
    od.point_count = 200;
    cloud[3 * 57 + 1] = NAN;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(roam_context_last_error(ctx)).find("point 57") != std::string::npos);
  }
  SUBCASE("an infinite placement") {
    od.point_count = 200;
    od.yaw = INFINITY;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
  }
  SUBCASE("both or neither of points and mesh_path, a bad stride") {
    od.point_count = 200;
    od.mesh_path = kChair.c_str();
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
    od.mesh_path = nullptr;
    od.points = nullptr;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
    od.points = cloud.data();
    od.point_stride = 8;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_INVALID_ARGUMENT);
  }
  SUBCASE("struct size, NULL desc and NULL out") {
    od.point_count = 200;
    CHECK(roam_object_create(ctx, nullptr, &object) == ROAM_ERROR_INVALID_ARGUMENT);
    CHECK(roam_object_create(ctx, &od, nullptr) == ROAM_ERROR_INVALID_ARGUMENT);
    od.struct_size -= 4;
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_STRUCT_SIZE);
  }
  SUBCASE("a mesh file that is missing or not a mesh") {
    od.points = nullptr;
    const std::string missing = std::string(ROAM_TEST_OUTPUT_DIR) + "/no_such_seat.obj";
    od.mesh_path = missing.c_str();
    CHECK(roam_object_create(ctx, &od, &object) == ROAM_ERROR_IO);
    od.mesh_path = kBundle.c_str();  // not an OBJ / glTF
    CHECK(roam_object_create(ctx, &od, &object) < 0);
  }
  CHECK(object.id == 0);
  SUBCASE("a valid strided cloud is accepted and can be destroyed once") {
    std::vector<float> padded;
    for (int i = 0; i < 200; ++i) padded.insert(padded.end(), {cloud[3 * i], cloud[3 * i + 1], cloud[3 * i + 2], 99.0f});
    od.points = padded.data();
    od.point_count = 200;
    od.point_stride = 4 * sizeof(float);
    REQUIRE(roam_object_create(ctx, &od, &object) == ROAM_OK);
    CHECK(roam_object_destroy(ctx, object) == ROAM_OK);
    CHECK(roam_object_destroy(ctx, object) == ROAM_ERROR_INVALID_HANDLE);
  }
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: bad goal descs and handles are refused") {
  roam_context* ctx = Create();
  const roam_object chair = Chair(ctx);
  roam_goal_desc desc = roam_goal_desc_default();
  desc.object = chair;
  roam_goal_ticket ticket{};
  CHECK(roam_goal_submit(ctx, nullptr, &ticket) == ROAM_ERROR_INVALID_ARGUMENT);
  CHECK(roam_goal_submit(ctx, &desc, nullptr) == ROAM_ERROR_INVALID_ARGUMENT);
  desc.struct_size = 4;
  CHECK(roam_goal_submit(ctx, &desc, &ticket) == ROAM_ERROR_STRUCT_SIZE);
  desc = roam_goal_desc_default();
  desc.object = roam_object{0};
  CHECK(roam_goal_submit(ctx, &desc, &ticket) == ROAM_ERROR_INVALID_HANDLE);
  desc.object = chair;
  desc.action = static_cast<roam_action>(7);
  CHECK(roam_goal_submit(ctx, &desc, &ticket) == ROAM_ERROR_INVALID_ARGUMENT);
  desc.action = ROAM_ACTION_SIT;
  desc.yaw_starts = 65;
  CHECK(roam_goal_submit(ctx, &desc, &ticket) == ROAM_ERROR_INVALID_ARGUMENT);
  desc.yaw_starts = 0;
  desc.reference = roam_goal_reference{12345};
  CHECK(roam_goal_submit(ctx, &desc, &ticket) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(ticket.id == 0);
  roam_goal_result result = roam_goal_result_default();
  CHECK(roam_goal_poll(ctx, roam_goal_ticket{0}, &result) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(roam_goal_wait(ctx, roam_goal_ticket{77}, 10, &result) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(roam_goal_cancel(ctx, roam_goal_ticket{77}) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(roam_goal_release(ctx, roam_goal_ticket{77}) == ROAM_ERROR_INVALID_HANDLE);
  roam_context_destroy(ctx);
}

struct CallbackLog {
  int calls = 0;
  uint32_t ticket = 0;
  roam_result status = 1;
};

void OnGoal(roam_goal_ticket ticket, const roam_goal_result* result, void* user) {
  auto* log = static_cast<CallbackLog*>(user);
  ++log->calls;
  log->ticket = ticket.id;
  log->status = result->status;
}

TEST_CASE("goal ABI: a request runs to a result; its callback fires once, only inside roam_pump") {
  roam_context* ctx = Create(1);
  const roam_object chair = Chair(ctx);
  CallbackLog log;
  const roam_goal_ticket ticket = Submit(ctx, chair, 0, OnGoal, &log);
  roam_goal_result result = roam_goal_result_default();
  const roam_result polled = roam_goal_poll(ctx, ticket, &result);
  CHECK((polled == ROAM_NOT_READY || polled == ROAM_OK));
  REQUIRE(roam_goal_wait(ctx, ticket, 60000, &result) == ROAM_OK);
  CHECK(log.calls == 0);  // never from a worker thread
  CHECK(result.status == ROAM_OK);
  CHECK(result.joint_count == ROAM_CANONICAL_JOINT_COUNT);
  CHECK(result.stage_count == 3);
  CHECK(std::isfinite(result.energy));
  CHECK(result.iterations > 0);
  CHECK(result.milliseconds > 0.0f);
  CHECK(std::string(result.reference_name) == "sit_chair");
  CHECK(result.message[0] == '\0');
  // The hips sit on the chair (seat height 0.455 m) and the root position is joint 0's.
  CHECK(result.world_positions[0][1] > 0.455f);
  CHECK(result.world_positions[0][1] < 0.455f + 0.25f);
  CHECK(result.world_positions[0][0] == result.root_translation[0]);
  uint32_t fired = 0;
  CHECK(roam_pump(ctx, 0, &fired) == ROAM_OK);
  CHECK(fired == 1);
  CHECK(log.calls == 1);
  CHECK(log.ticket == ticket.id);
  CHECK(log.status == ROAM_OK);
  CHECK(roam_pump(ctx, 0, &fired) == ROAM_OK);
  CHECK(fired == 0);
  // Poll after the end keeps returning the same result until the ticket is released.
  roam_goal_result again = roam_goal_result_default();
  CHECK(roam_goal_poll(ctx, ticket, &again) == ROAM_OK);
  CHECK(std::memcmp(again.world_positions, result.world_positions, sizeof result.world_positions) == 0);
  CHECK(roam_goal_release(ctx, ticket) == ROAM_OK);
  CHECK(roam_goal_poll(ctx, ticket, &again) == ROAM_ERROR_INVALID_HANDLE);
  CHECK(roam_goal_release(ctx, ticket) == ROAM_ERROR_INVALID_HANDLE);
  // A wrong result struct size is refused.
  roam_goal_result small = roam_goal_result_default();
  small.struct_size = 16;
  const roam_goal_ticket other = Submit(ctx, chair);
  CHECK(roam_goal_poll(ctx, other, &small) == ROAM_ERROR_STRUCT_SIZE);
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: cancel ends queued and running requests, idempotently") {
  roam_context* ctx = Create(1);
  const roam_object chair = Chair(ctx);
  CallbackLog log;
  const roam_goal_ticket running = Submit(ctx, chair);
  const roam_goal_ticket queued = Submit(ctx, chair, 0, OnGoal, &log);
  roam_goal_result result = roam_goal_result_default();
  // The single worker is busy with the first, so the second is still queued.
  CHECK(roam_goal_cancel(ctx, queued) == ROAM_OK);
  CHECK(roam_goal_poll(ctx, queued, &result) == ROAM_ERROR_CANCELLED);
  CHECK(result.status == ROAM_ERROR_CANCELLED);
  CHECK(roam_goal_cancel(ctx, queued) == ROAM_OK);
  // Let the first start (a solve takes ~0.5 s), then cancel it mid-run.
  CHECK(roam_goal_wait(ctx, running, 20, nullptr) == ROAM_TIMEOUT);
  const auto cancelled_at = std::chrono::steady_clock::now();
  CHECK(roam_goal_cancel(ctx, running) == ROAM_OK);
  const roam_result r = roam_goal_wait(ctx, running, 10000, &result);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cancelled_at).count();
  MESSAGE("a running request ended " << ms << " ms after roam_goal_cancel (the 50 ms target is measured in roam_bench)");
  CHECK(r == ROAM_ERROR_CANCELLED);
  CHECK(roam_goal_cancel(ctx, running) == ROAM_OK);
  uint32_t fired = 0;
  CHECK(roam_pump(ctx, 0, &fired) == ROAM_OK);
  CHECK(log.calls == 1);  // cancellation ends a request too
  CHECK(log.status == ROAM_ERROR_CANCELLED);
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: a full queue and a full ticket table have their own errors; wait times out") {
  roam_context* ctx = Create(1, /*max_pending=*/2, /*max_tickets=*/3);
  const roam_object chair = Chair(ctx);
  const roam_goal_ticket a = Submit(ctx, chair);
  const roam_goal_ticket b = Submit(ctx, chair);
  roam_goal_desc desc = roam_goal_desc_default();
  desc.object = chair;
  roam_goal_ticket c{};
  CHECK(roam_goal_submit(ctx, &desc, &c) == ROAM_ERROR_QUEUE_FULL);
  CHECK(roam_goal_wait(ctx, b, 0, nullptr) == ROAM_TIMEOUT);  // queued behind a
  CHECK(roam_goal_cancel(ctx, b) == ROAM_OK);                 // frees a queue place
  REQUIRE(roam_goal_submit(ctx, &desc, &c) == ROAM_OK);
  CHECK(roam_goal_cancel(ctx, c) == ROAM_OK);
  // Three tickets are unreleased now (a, b, c): the table is full even though the queue is not.
  roam_goal_ticket d{};
  CHECK(roam_goal_submit(ctx, &desc, &d) == ROAM_ERROR_CAPACITY);
  CHECK(roam_goal_release(ctx, b) == ROAM_OK);
  CHECK(roam_goal_submit(ctx, &desc, &d) == ROAM_OK);
  (void)a;
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: destroying a context with pending requests frees them and does not hang") {
  CallbackLog log;
  auto round = [&] {
    roam_context* ctx = Create(2);
    const roam_object chair = Chair(ctx);
    for (int i = 0; i < 10; ++i) Submit(ctx, chair, 0, OnGoal, &log);
    roam_object_destroy(ctx, chair);  // requests keep their own reference to the object
    roam_context_destroy(ctx);        // two running, eight queued: all dropped, workers joined
  };
  round();  // first use initialises the library's immutable statics (canonical skeleton, ...)
  const size_t before = mallinfo2().uordblks;
  round();
  const size_t after = mallinfo2().uordblks;
  MESSAGE("heap in use before a context with 10 pending requests " << before << " B, after destroying it " << after << " B");
  CHECK(log.calls == 0);
  // A leaked request keeps its object alive: the 2000-point cloud alone is 24 KB, the mesh more.
  CHECK(after <= before + 16 * 1024);
}

TEST_CASE("goal ABI: ROAM_SEAT_ANY tries every sit pair and reports the one it chose") {
  roam_context* ctx = Create(1);
  const roam_object chair = Chair(ctx);
  const roam_goal_ticket any = Submit(ctx, chair, 0, nullptr, nullptr, ROAM_SEAT_ANY);
  const roam_goal_ticket stool = Submit(ctx, chair, 0, nullptr, nullptr, ROAM_SEAT_STOOL);
  roam_goal_result a = roam_goal_result_default(), s = a;
  REQUIRE(roam_goal_wait(ctx, any, 60000, &a) == ROAM_OK);
  REQUIRE(roam_goal_wait(ctx, stool, 60000, &s) == ROAM_OK);
  const std::string chosen = a.reference_name;
  MESSAGE("ROAM_SEAT_ANY chose " << chosen << " on the test chair");
  CHECK((chosen == "sit_chair" || chosen == "sit_sofa" || chosen == "sit_stool"));
  CHECK(std::string(s.reference_name) == "sit_stool");
  CHECK(a.iterations > s.iterations);  // three pairs screened instead of one
  roam_goal_desc desc = roam_goal_desc_default();
  desc.object = chair;
  desc.category = static_cast<roam_seat_category>(9);
  roam_goal_ticket bad{};
  CHECK(roam_goal_submit(ctx, &desc, &bad) == ROAM_ERROR_INVALID_ARGUMENT);
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: the same seed gives bitwise the same pose on any worker; another seed still sits") {
  roam_context* ctx = Create(2);
  const roam_object chair = Chair(ctx);
  const roam_goal_ticket t1 = Submit(ctx, chair, 1), t2 = Submit(ctx, chair, 1), t3 = Submit(ctx, chair, 5);
  roam_goal_result r1 = roam_goal_result_default(), r2 = r1, r3 = r1;
  REQUIRE(roam_goal_wait(ctx, t1, 60000, &r1) == ROAM_OK);
  REQUIRE(roam_goal_wait(ctx, t2, 60000, &r2) == ROAM_OK);
  REQUIRE(roam_goal_wait(ctx, t3, 60000, &r3) == ROAM_OK);
  CHECK(std::memcmp(r1.local_rotations, r2.local_rotations, sizeof r1.local_rotations) == 0);
  CHECK(std::memcmp(r1.root_translation, r2.root_translation, sizeof r1.root_translation) == 0);
  CHECK(r1.energy == r2.energy);
  CHECK(std::memcmp(r1.local_rotations, r3.local_rotations, sizeof r1.local_rotations) != 0);
  CHECK(r3.world_positions[0][1] > 0.455f);
  roam_context_destroy(ctx);
}

TEST_CASE("goal ABI: a host reference pair is used for its action and reproduces itself on its own object") {
  roam_context* ctx = Create(1);
  const roam_object chair = Chair(ctx);
  const roam_goal_ticket first = Submit(ctx, chair);
  roam_goal_result built_in = roam_goal_result_default();
  REQUIRE(roam_goal_wait(ctx, first, 60000, &built_in) == ROAM_OK);
  // Register that pose, on the same chair, as the host's own "sit on a chair" pair.
  roam_goal_reference_desc rd = roam_goal_reference_desc_default();
  rd.action = ROAM_ACTION_SIT;
  rd.category = ROAM_SEAT_CHAIR;
  rd.object = chair;
  std::memcpy(rd.root_translation, built_in.root_translation, sizeof rd.root_translation);
  rd.local_rotations = &built_in.local_rotations[0][0];
  rd.name = "host_chair";
  roam_goal_reference reference{};
  REQUIRE(roam_goal_reference_create(ctx, &rd, &reference) == ROAM_OK);
  const roam_goal_ticket second = Submit(ctx, chair);  // picked by action and category: the newest pair
  roam_goal_result own = roam_goal_result_default();
  REQUIRE(roam_goal_wait(ctx, second, 60000, &own) == ROAM_OK);
  CHECK(std::string(own.reference_name) == "host_chair");
  float mean = 0.0f;
  for (int j = 0; j < ROAM_CANONICAL_JOINT_COUNT; ++j) {
    const float dx = own.world_positions[j][0] - built_in.world_positions[j][0];
    const float dy = own.world_positions[j][1] - built_in.world_positions[j][1];
    const float dz = own.world_positions[j][2] - built_in.world_positions[j][2];
    mean += std::sqrt(dx * dx + dy * dy + dz * dz) / ROAM_CANONICAL_JOINT_COUNT;
  }
  MESSAGE("a pair transferred onto its own object moves its joints by " << mean << " m on average");
  CHECK(mean < 0.03f);
  rd.local_rotations = nullptr;
  CHECK(roam_goal_reference_create(ctx, &rd, &reference) == ROAM_ERROR_INVALID_ARGUMENT);
  roam_context_destroy(ctx);
}

// The service is equivariant: a seat turned about +Y and moved gets the goal pose turned and
// moved with it (same seed, so the same query set).
TEST_CASE("goal ABI: goal poses follow 8 random yaw + translation placements of the seat") {
  roam_context* ctx = Create(2);
  const roam_object base = Chair(ctx);
  const roam_goal_ticket base_ticket = Submit(ctx, base);
  struct Placement {
    float yaw, tx, ty, tz;
    roam_object object;
    roam_goal_ticket ticket;
  };
  std::vector<Placement> placements;
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(state >> 40) / static_cast<float>(1u << 24);
  };
  for (int i = 0; i < 8; ++i) {
    Placement p{6.2831853f * next(), 4.0f * next() - 2.0f, 0.3f * next(), 4.0f * next() - 2.0f, {}, {}};
    p.object = Chair(ctx, p.yaw, p.tx, p.ty, p.tz);
    p.ticket = Submit(ctx, p.object);
    placements.push_back(p);
  }
  roam_goal_result base_result = roam_goal_result_default();
  REQUIRE(roam_goal_wait(ctx, base_ticket, 60000, &base_result) == ROAM_OK);
  for (const Placement& p : placements) {
    roam_goal_result r = roam_goal_result_default();
    REQUIRE(roam_goal_wait(ctx, p.ticket, 60000, &r) == ROAM_OK);
    const float c = std::cos(p.yaw), s = std::sin(p.yaw);
    float mean = 0.0f;
    for (int j = 0; j < ROAM_CANONICAL_JOINT_COUNT; ++j) {
      const float* q = base_result.world_positions[j];
      const float x = c * q[0] + s * q[2] + p.tx, y = q[1] + p.ty, z = -s * q[0] + c * q[2] + p.tz;  // R_y(yaw) q + t
      mean += std::sqrt((r.world_positions[j][0] - x) * (r.world_positions[j][0] - x) + (r.world_positions[j][1] - y) * (r.world_positions[j][1] - y) +
                        (r.world_positions[j][2] - z) * (r.world_positions[j][2] - z)) /
              ROAM_CANONICAL_JOINT_COUNT;
    }
    INFO("yaw " << p.yaw << " rad, translation (" << p.tx << ", " << p.ty << ", " << p.tz << "): mean joint distance " << mean << " m");
    CHECK(mean <= 0.02f);
  }
  roam_context_destroy(ctx);
}

}  // namespace
