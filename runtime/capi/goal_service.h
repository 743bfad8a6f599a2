// The asynchronous goal-pose service behind roam_goal_*: a bounded queue, worker threads
// that run gps::SolveGoalPose, and a ticket table. Requests hold shared references to their
// object and reference pair, so destroying either while a request is pending is safe.
// All state is guarded by one mutex; callbacks run in Pump() with the mutex released.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "capi/handle_pool.h"
#include "geometry/mesh.h"
#include "gps/goal_solver.h"
#include "roam.h"

namespace roam::capi {

// An encoded object: its world-space cloud (for the snap point), latent, and the mesh it
// came from (empty for clouds; used by roam_goal_export).
struct StoredObject {
  std::vector<math::Vec3> cloud;
  ndf::ObjectLatent latent;
  TriangleMesh mesh;
};

// A reference pair as the context keeps it: the source, and its preparation for seed 1.
struct StoredReference {
  gps::GoalReference source;
  roam_seat_category category = ROAM_SEAT_ANY;
  std::shared_ptr<const gps::PreparedReference> prepared;  // query seed 1
};

struct GoalRequest {
  std::shared_ptr<const StoredObject> object;
  std::vector<std::shared_ptr<const StoredReference>> references;  // candidates, chosen by energy
  uint32_t seed = 1;
  int yaw_starts = gps::kDefaultYawStarts;
  int threads = 1;
  roam_action action = ROAM_ACTION_SIT;
  roam_goal_callback callback = nullptr;
  void* user_data = nullptr;
  // Below: owned by the service, guarded by its mutex (cancel is also read by the worker).
  std::atomic<bool> cancel{false};
  enum class State { kQueued, kRunning, kEnded } state = State::kQueued;
  roam_goal_result result{};
};

class GoalService {
 public:
  GoalService(const ndf::NdfModel* model, uint32_t threads, uint32_t max_pending, uint32_t max_tickets);
  ~GoalService();  // cancels everything, joins the workers
  GoalService(const GoalService&) = delete;
  GoalService& operator=(const GoalService&) = delete;

  // ROAM_ERROR_QUEUE_FULL / ROAM_ERROR_CAPACITY as documented in roam.h.
  roam_result Submit(std::shared_ptr<GoalRequest> request, uint32_t* ticket);
  roam_result Poll(uint32_t ticket, roam_goal_result* out);
  roam_result Wait(uint32_t ticket, uint32_t timeout_ms, roam_goal_result* out);
  roam_result Cancel(uint32_t ticket);
  roam_result Release(uint32_t ticket);
  uint32_t Pump(uint32_t max_callbacks);

 private:
  void WorkerLoop();
  void Solve(GoalRequest& request, gps::SpdEnergy& energy);
  void EndLocked(const std::shared_ptr<GoalRequest>& request, uint32_t ticket);
  roam_result StatusLocked(const GoalRequest& request, roam_goal_result* out) const;

  const ndf::NdfModel* model_;
  uint32_t max_pending_;
  std::mutex mutex_;
  std::condition_variable work_ready_, request_ended_;
  bool stopping_ = false;
  uint32_t running_ = 0;
  std::pmr::memory_resource* heap_ = std::pmr::get_default_resource();
  HandlePool<std::shared_ptr<GoalRequest>> tickets_;
  std::deque<std::pair<uint32_t, std::shared_ptr<GoalRequest>>> queue_;
  std::deque<uint32_t> ended_;  // tickets whose callback is due
  std::vector<std::thread> workers_;
};

}  // namespace roam::capi
