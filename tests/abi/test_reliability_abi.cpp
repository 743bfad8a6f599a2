// Reliability through the public C ABI (docs/reliability.md): a stress run of many host
// threads against one context, and determinism of goal poses and animation frames across
// runs and thread counts. Both also run under the sanitizers (sdk/roam test --sanitize).
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "counting_allocator.h"
#include "roam.h"

namespace {

const std::string kBundle = std::string(ROAM_SDK_DIR) + "/models/roam_default.roam";
const std::string kChair = std::string(ROAM_TEST_DATA_DIR) + "/seats/chair_910000.obj";

// ROAM_STRESS_REQUESTS overrides the request count (the 1000 by default).
int StressRequests() {
  const char* n = std::getenv("ROAM_STRESS_REQUESTS");
  return n ? std::max(1, std::atoi(n)) : 1000;
}

roam_context* Create(uint32_t workers, uint32_t max_characters, CountingAllocator* allocator = nullptr) {
  roam_context_desc desc = roam_context_desc_default();
  desc.bundle_path = kBundle.c_str();
  desc.worker_threads = workers;
  desc.max_characters = max_characters;
  if (allocator) desc.allocator = {CountingAllocator::Alloc, CountingAllocator::Free, allocator};
  roam_context* ctx = nullptr;
  REQUIRE(roam_context_create(&desc, &ctx) == ROAM_OK);
  return ctx;
}

roam_object Chair(roam_context* ctx, float yaw, float x) {
  roam_object_desc desc = roam_object_desc_default();
  desc.mesh_path = kChair.c_str();
  desc.yaw = yaw;
  desc.translation[0] = x;
  roam_object object{};
  REQUIRE(roam_object_create(ctx, &desc, &object) == ROAM_OK);
  return object;
}

roam_character Walker(roam_context* ctx, int i) {
  roam_character_desc cd = roam_character_desc_default();
  cd.position[0] = 1.5f * (i % 8), cd.position[2] = 1.5f * (i / 8);
  roam_character c{};
  REQUIRE(roam_character_create(ctx, &cd, &c) == ROAM_OK);
  return c;
}

// Goal callbacks fire inside roam_pump on the pumping thread; the tickets they report are
// released by that thread right after the pump (a callback itself does not call back in).
struct CallbackCount {
  std::atomic<int> ok{0}, cancelled{0}, other{0};
  std::vector<roam_goal_ticket> to_release;  // only touched on the pumping thread
};
void CountCallback(roam_goal_ticket ticket, const roam_goal_result* result, void* user) {
  auto* count = static_cast<CallbackCount*>(user);
  if (result->status == ROAM_OK && std::isfinite(result->world_positions[0][1])) count->ok++;
  else if (result->status == ROAM_ERROR_CANCELLED) count->cancelled++;
  else count->other++;
  count->to_release.push_back(ticket);
}

TEST_CASE("stress: 8 host threads submit goal requests with random cancels, waits and releases while 32 characters step") {
  const int total = StressRequests();
  CountingAllocator allocator;
  roam_context* ctx = Create(2, 32, &allocator);
  const roam_object objects[3] = {Chair(ctx, 0.0f, 0.0f), Chair(ctx, 1.0f, 3.0f), Chair(ctx, -2.0f, -3.0f)};
  std::vector<roam_character> characters;
  for (int i = 0; i < 32; ++i) characters.push_back(Walker(ctx, i));

  std::mutex api;  // roam.h: a context is externally synchronised, one calling thread at a time
  std::atomic<int> next{0}, done_ok{0}, done_cancelled{0}, released_pending{0}, bad_state{0}, retries{0};
  std::atomic<bool> stop_stepping{false};
  std::mutex problems_lock;
  std::vector<std::string> problems;  // what went wrong, for the report
  auto bad = [&](const char* what, int result) {
    bad_state++;
    std::lock_guard<std::mutex> lock(problems_lock);
    problems.push_back(std::string(what) + ": " + roam_result_string(static_cast<roam_result>(result)));
  };
  CallbackCount callbacks;
  std::atomic<int> with_callback{0};

  auto host = [&](int id) {
    std::mt19937 rng(1234 + id);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (;;) {
      const int n = next.fetch_add(1);
      if (n >= total) return;
      roam_goal_desc desc = roam_goal_desc_default();
      desc.object = objects[n % 3];
      desc.category = ROAM_SEAT_CHAIR;
      desc.seed = 1 + n % 5;
      desc.yaw_starts = 1 + n % 2;  // the short solves: the run is about the request life cycle
      const bool callback = u(rng) < 0.3f;
      if (callback) desc.callback = CountCallback, desc.user_data = &callbacks;
      roam_goal_ticket ticket{};
      for (;;) {  // a full queue or ticket table is a documented, retryable result
        roam_result r;
        {
          std::lock_guard<std::mutex> lock(api);
          r = roam_goal_submit(ctx, &desc, &ticket);
        }
        if (r == ROAM_OK) break;
        if (r != ROAM_ERROR_QUEUE_FULL && r != ROAM_ERROR_CAPACITY) {
          bad("submit", r);
          return;
        }
        retries++;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      const float choice = u(rng);
      if (choice < 0.10f) {  // released at once, pending or not: no callback, handle stale
        std::lock_guard<std::mutex> lock(api);
        roam_goal_result result = roam_goal_result_default();
        const roam_result before = roam_goal_poll(ctx, ticket, &result);
        if (const roam_result r = roam_goal_release(ctx, ticket); r != ROAM_OK) bad("release", r);
        if (const roam_result r = roam_goal_poll(ctx, ticket, nullptr); r != ROAM_ERROR_INVALID_HANDLE) bad("poll after release", r);
        if (before == ROAM_NOT_READY) released_pending++;
        else if (before == ROAM_OK) done_ok++;
        else if (before == ROAM_ERROR_CANCELLED) done_cancelled++;
        else bad("poll before release", before);
        continue;
      }
      if (choice < 0.95f) {  // cancelled after a random short while (queued, running or just done)
        std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(3000 * u(rng))));
        std::lock_guard<std::mutex> lock(api);
        if (const roam_result r = roam_goal_cancel(ctx, ticket); r != ROAM_OK) bad("cancel", r);
        if (const roam_result r = roam_goal_cancel(ctx, ticket); r != ROAM_OK) bad("second cancel", r);  // idempotent
      }
      if (callback) {  // fire and forget: the callback reports it, the pumping thread releases it
        with_callback++;
        continue;
      }
      // Waited for by polling (wait with a 0 ms timeout) and sleeping outside the lock, so
      // the other threads get the context in between.
      roam_result status = ROAM_NOT_READY;
      roam_goal_result result = roam_goal_result_default();
      for (int slice = 0; status == ROAM_NOT_READY || status == ROAM_TIMEOUT; ++slice) {
        {
          std::lock_guard<std::mutex> lock(api);
          status = roam_goal_wait(ctx, ticket, 0, &result);
        }
        if (slice > 120000) break;  // a request that never ends (2 minutes): fails below
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (status == ROAM_OK && result.status == ROAM_OK && std::isfinite(result.world_positions[0][1])) {
        done_ok++;
      } else if (status == ROAM_ERROR_CANCELLED && result.status == ROAM_ERROR_CANCELLED) {
        done_cancelled++;
      } else {
        bad(("wait: result status " + std::to_string(result.status)).c_str(), status);
      }
      std::lock_guard<std::mutex> lock(api);
      if (const roam_result r = roam_goal_release(ctx, ticket); r != ROAM_OK) bad("release after wait", r);
    }
  };

  std::vector<float> hip_heights;
  std::thread stepper([&] {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    while (!stop_stepping) {
      {
        std::lock_guard<std::mutex> lock(api);
        for (size_t i = 0; i < characters.size(); i += 5) {
          roam_character_control c = roam_character_control_default();
          c.move_direction[0] = u(rng), c.move_direction[2] = u(rng);
          c.speed = 0.5f + 0.5f * u(rng);
          roam_character_set_control(ctx, characters[i], &c);
        }
        if (const roam_result r = roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS); r != ROAM_OK) bad("step", r);
        if (const roam_result r = roam_pump(ctx, 0, nullptr); r != ROAM_OK) bad("pump", r);
        for (roam_goal_ticket t : callbacks.to_release) {
          if (const roam_result r = roam_goal_release(ctx, t); r != ROAM_OK) bad("release after callback", r);
        }
        callbacks.to_release.clear();
        float positions[ROAM_CANONICAL_JOINT_COUNT * 3];
        roam_pose pose = roam_pose_default();
        pose.joint_capacity = ROAM_CANONICAL_JOINT_COUNT;
        pose.model_positions = positions;
        if (const roam_result r = roam_character_get_pose(ctx, characters[7], &pose); r != ROAM_OK) bad("get_pose", r);
        hip_heights.push_back(pose.root_translation[1]);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(30));  // a 30 fps game loop, more or less
    }
  });
  std::vector<std::thread> hosts;
  for (int i = 0; i < 8; ++i) hosts.emplace_back(host, i);
  for (std::thread& t : hosts) t.join();
  // Let the pump fire the remaining callbacks.
  auto fired = [&] { return callbacks.ok + callbacks.cancelled + callbacks.other; };
  for (int i = 0; i < 120000 && fired() < with_callback; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  stop_stepping = true;
  stepper.join();

  MESSAGE(total << " requests: " << done_ok.load() + callbacks.ok.load() << " solved, " << done_cancelled.load() + callbacks.cancelled.load()
                << " cancelled, " << released_pending.load() << " released while pending (" << with_callback.load()
                << " reported by callback), " << retries.load() << " submit retries; " << hip_heights.size() << " frames stepped");
  for (size_t i = 0; i < problems.size() && i < 10; ++i) MESSAGE(problems[i]);
  CHECK(bad_state.load() == 0);
  CHECK(callbacks.other == 0);
  CHECK(fired() == with_callback);  // every ticket with a callback reported exactly once
  // Every ticket ended in a documented state: solved, cancelled, or released while pending.
  CHECK(done_ok + done_cancelled + released_pending + callbacks.ok + callbacks.cancelled == total);
  CHECK(done_ok + callbacks.ok > 0);
  CHECK(done_cancelled + callbacks.cancelled > 0);
  CHECK(!hip_heights.empty());
  for (float h : hip_heights) REQUIRE(std::isfinite(h));
  roam_context_destroy(ctx);
  CHECK(allocator.live == 0);  // everything the context took from the host allocator came back
}

// A chair goal pose, submitted and waited for (seed 0: the default).
roam_goal_result SolveChair(roam_context* ctx, roam_object chair, uint32_t seed, uint32_t threads) {
  roam_goal_desc desc = roam_goal_desc_default();
  desc.object = chair;
  desc.category = ROAM_SEAT_CHAIR;
  desc.seed = seed;
  desc.threads = threads;
  roam_goal_ticket ticket{};
  REQUIRE(roam_goal_submit(ctx, &desc, &ticket) == ROAM_OK);
  roam_goal_result result = roam_goal_result_default();
  REQUIRE(roam_goal_wait(ctx, ticket, 120000, &result) == ROAM_OK);
  return result;
}

// One goal pose on the chair, solved in a fresh context.
roam_goal_result SolveOnce(uint32_t workers, uint32_t threads, uint32_t seed) {
  roam_context* ctx = Create(workers, 0);
  const roam_goal_result result = SolveChair(ctx, Chair(ctx, 0.4f, 0.5f), seed, threads);
  roam_context_destroy(ctx);
  return result;
}

bool SamePose(const roam_goal_result& a, const roam_goal_result& b) {
  return std::memcmp(a.local_rotations, b.local_rotations, sizeof a.local_rotations) == 0 &&
         std::memcmp(a.world_positions, b.world_positions, sizeof a.world_positions) == 0 &&
         std::memcmp(a.root_translation, b.root_translation, sizeof a.root_translation) == 0 && a.energy == b.energy &&
         a.iterations == b.iterations;
}

TEST_CASE("determinism: the same goal request gives bitwise the same pose in new contexts, on 1 or 3 workers, with 1 or 2 threads") {
  const roam_goal_result base = SolveOnce(1, 1, 7);
  CHECK(SamePose(base, SolveOnce(1, 1, 7)));  // another run
  CHECK(SamePose(base, SolveOnce(3, 1, 7)));  // other worker counts
  CHECK(SamePose(base, SolveOnce(1, 2, 7)));  // the starts screened on two threads
  CHECK_FALSE(SamePose(base, SolveOnce(1, 1, 8)));  // and the seed does matter
}

// 240 frames of one character walking to the chair and sitting, in a fresh context, every
// frame's root, rotations and joint positions recorded. `others`: characters stepped alongside.
std::vector<float> AnimateOnce(int others) {
  roam_context* ctx = Create(1, 1 + others);
  const roam_object chair = Chair(ctx, 0.0f, 0.0f);
  const roam_goal_result goal = SolveChair(ctx, chair, 0, 0);
  roam_character_desc cd = roam_character_desc_default();
  cd.position[0] = 0.8f, cd.position[2] = 2.5f;
  roam_character c{};
  REQUIRE(roam_character_create(ctx, &cd, &c) == ROAM_OK);
  for (int i = 0; i < others; ++i) Walker(ctx, i + 9);
  roam_interact_desc interact = roam_interact_desc_default();
  interact.goal = &goal;
  interact.object = chair;
  REQUIRE(roam_character_interact(ctx, c, &interact) == ROAM_OK);
  std::vector<float> frames;
  for (int f = 0; f < 240; ++f) {
    REQUIRE(roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS) == ROAM_OK);
    float rotations[ROAM_CANONICAL_JOINT_COUNT * 4], positions[ROAM_CANONICAL_JOINT_COUNT * 3];
    roam_pose pose = roam_pose_default();
    pose.joint_capacity = ROAM_CANONICAL_JOINT_COUNT;
    pose.local_rotations = rotations;
    pose.model_positions = positions;
    REQUIRE(roam_character_get_pose(ctx, c, &pose) == ROAM_OK);
    frames.insert(frames.end(), pose.root_translation, pose.root_translation + 3);
    frames.insert(frames.end(), rotations, rotations + 4 * pose.joint_count);
    frames.insert(frames.end(), positions, positions + 3 * pose.joint_count);
  }
  roam_context_destroy(ctx);
  return frames;
}

TEST_CASE("determinism: the same character and inputs give bitwise the same animation frames in a new context") {
  const std::vector<float> a = AnimateOnce(0), b = AnimateOnce(0);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  // The documented exception (docs/reliability.md): in a batch with other characters the
  // network's products are matrix-matrix instead of matrix-vector, which sums in another
  // order; the frames then agree to rounding, not bit for bit.
  const std::vector<float> batched = AnimateOnce(7);
  REQUIRE(batched.size() == a.size());
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - batched[i]));
  MESSAGE("alone vs in a batch of 8, 240 frames: " << worst << " m at most");
  CHECK(worst < 0.01f);
}

}  // namespace
