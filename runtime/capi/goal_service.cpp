#include "capi/goal_service.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "math/rotation.h"

namespace roam::capi {
namespace {

void FillPose(const gps::SpdPose& pose, roam_goal_result* out) {
  std::array<math::Quat, kCanonicalJointCount> local, world;
  std::array<math::Vec3, kCanonicalJointCount> positions;
  gps::SpdPoseForwardKinematics(pose, local, world, positions);
  out->joint_count = kCanonicalJointCount;
  for (int a = 0; a < 3; ++a) out->root_translation[a] = pose.root_translation[a];
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const math::Quat& l = local[j];
    const math::Quat& w = world[j];
    const float lq[4] = {l.x(), l.y(), l.z(), l.w()}, wq[4] = {w.x(), w.y(), w.z(), w.w()};
    std::memcpy(out->local_rotations[j], lq, sizeof lq);
    std::memcpy(out->world_rotations[j], wq, sizeof wq);
    for (int a = 0; a < 3; ++a) out->world_positions[j][a] = positions[j][a];
  }
}

}  // namespace

GoalService::GoalService(const ndf::NdfModel* model, uint32_t threads, uint32_t max_pending, uint32_t max_tickets)
    : model_(model), max_pending_(max_pending), tickets_(max_tickets, heap_) {
  workers_.reserve(threads);
  for (uint32_t i = 0; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

GoalService::~GoalService() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
    tickets_.ForEach([](std::shared_ptr<GoalRequest>& r) { r->cancel.store(true, std::memory_order_relaxed); });
  }
  work_ready_.notify_all();
  for (std::thread& t : workers_) t.join();
}

roam_result GoalService::Submit(std::shared_ptr<GoalRequest> request, uint32_t* ticket) {
  std::lock_guard lock(mutex_);
  if (queue_.size() + running_ >= max_pending_) return ROAM_ERROR_QUEUE_FULL;
  request->result.struct_size = sizeof(roam_goal_result);
  request->result.action = request->action;
  request->result.status = ROAM_NOT_READY;
  const uint32_t id = tickets_.Insert(request);
  if (id == 0) return ROAM_ERROR_CAPACITY;
  queue_.emplace_back(id, std::move(request));
  *ticket = id;
  work_ready_.notify_one();
  return ROAM_OK;
}

roam_result GoalService::StatusLocked(const GoalRequest& request, roam_goal_result* out) const {
  if (request.state != GoalRequest::State::kEnded) return ROAM_NOT_READY;
  if (out != nullptr) *out = request.result;
  return request.result.status;
}

roam_result GoalService::Poll(uint32_t ticket, roam_goal_result* out) {
  std::lock_guard lock(mutex_);
  std::shared_ptr<GoalRequest>* request = tickets_.Get(ticket);
  if (request == nullptr) return ROAM_ERROR_INVALID_HANDLE;
  return StatusLocked(**request, out);
}

roam_result GoalService::Wait(uint32_t ticket, uint32_t timeout_ms, roam_goal_result* out) {
  std::unique_lock lock(mutex_);
  std::shared_ptr<GoalRequest>* slot = tickets_.Get(ticket);
  if (slot == nullptr) return ROAM_ERROR_INVALID_HANDLE;
  const std::shared_ptr<GoalRequest> request = *slot;  // survives a release by a callback elsewhere
  const bool ended = request_ended_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                                             [&] { return request->state == GoalRequest::State::kEnded; });
  if (!ended) return ROAM_TIMEOUT;
  return StatusLocked(*request, out);
}

void GoalService::EndLocked(const std::shared_ptr<GoalRequest>& request, uint32_t ticket) {
  request->state = GoalRequest::State::kEnded;
  if (request->callback != nullptr) ended_.push_back(ticket);
  request_ended_.notify_all();
}

roam_result GoalService::Cancel(uint32_t ticket) {
  std::lock_guard lock(mutex_);
  std::shared_ptr<GoalRequest>* slot = tickets_.Get(ticket);
  if (slot == nullptr) return ROAM_ERROR_INVALID_HANDLE;
  const std::shared_ptr<GoalRequest> request = *slot;
  request->cancel.store(true, std::memory_order_relaxed);
  if (request->state == GoalRequest::State::kQueued) {
    std::erase_if(queue_, [&](const auto& entry) { return entry.first == ticket; });
    request->result.status = ROAM_ERROR_CANCELLED;
    std::strncpy(request->result.message, "cancelled before it started", sizeof request->result.message - 1);
    EndLocked(request, ticket);
  }
  return ROAM_OK;  // a running request ends as cancelled at its next iteration
}

roam_result GoalService::Release(uint32_t ticket) {
  std::lock_guard lock(mutex_);
  std::shared_ptr<GoalRequest>* slot = tickets_.Get(ticket);
  if (slot == nullptr) return ROAM_ERROR_INVALID_HANDLE;
  (*slot)->cancel.store(true, std::memory_order_relaxed);
  std::erase_if(queue_, [&](const auto& entry) { return entry.first == ticket; });
  std::erase(ended_, ticket);
  tickets_.Erase(ticket);  // a running worker keeps its own reference until it finishes
  return ROAM_OK;
}

uint32_t GoalService::Pump(uint32_t max_callbacks) {
  uint32_t fired = 0;
  while (max_callbacks == 0 || fired < max_callbacks) {
    roam_goal_callback callback = nullptr;
    void* user_data = nullptr;
    roam_goal_result result;
    uint32_t ticket = 0;
    {
      std::lock_guard lock(mutex_);
      if (ended_.empty()) break;
      ticket = ended_.front();
      ended_.pop_front();
      std::shared_ptr<GoalRequest>* slot = tickets_.Get(ticket);
      if (slot == nullptr) continue;
      callback = (*slot)->callback;
      user_data = (*slot)->user_data;
      result = (*slot)->result;
    }
    callback(roam_goal_ticket{ticket}, &result, user_data);  // unlocked: it may call back into the ABI
    ++fired;
  }
  return fired;
}

void GoalService::WorkerLoop() {
  gps::SpdEnergy energy;  // per worker: its buffers are reused by every request
  std::unique_lock lock(mutex_);
  while (true) {
    work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    auto [ticket, request] = std::move(queue_.front());
    queue_.pop_front();
    request->state = GoalRequest::State::kRunning;
    ++running_;
    lock.unlock();
    Solve(*request, energy);
    lock.lock();
    --running_;
    EndLocked(request, ticket);
  }
}

void GoalService::Solve(GoalRequest& request, gps::SpdEnergy& energy) {
  const auto start = std::chrono::steady_clock::now();
  roam_goal_result& out = request.result;  // only this worker writes it while running
  Status status = CatchAsStatus("goal pose", ROAM_ERROR_INTERNAL, [&]() -> Status {
    std::vector<std::shared_ptr<const gps::PreparedReference>> prepared;
    std::vector<const gps::PreparedReference*> candidates;
    for (const auto& reference : request.references) {
      prepared.push_back(reference->prepared);
      if (request.seed != 1) {  // another query set: prepare the pair for it here, off the host thread
        gps::SpdQueryOptions queries;
        queries.seed = request.seed;
        auto own = std::make_shared<gps::PreparedReference>();
        ROAM_RETURN_IF_ERROR(gps::PrepareReference(*model_, reference->source, reference->prepared->priors.limits, queries, own.get()));
        prepared.back() = std::move(own);
      }
      candidates.push_back(prepared.back().get());
    }
    gps::GoalOptions options = gps::DefaultGoalOptions();
    options.yaw_starts = request.yaw_starts;
    options.threads = request.threads;
    options.cancel = &request.cancel;
    gps::GoalResult result;
    ROAM_RETURN_IF_ERROR(gps::SolveGoalPose(*model_, candidates, request.object->latent, request.object->cloud, options, &energy, &result));
    std::strncpy(out.reference_name, request.references[result.chosen_reference]->source.name.c_str(), ROAM_NAME_CAPACITY - 1);
    FillPose(result.pose, &out);
    out.stage_count = static_cast<uint32_t>(std::min<size_t>(result.stage_energy.size(), ROAM_MAX_GOAL_STAGES));
    for (uint32_t s = 0; s < out.stage_count; ++s) out.stage_energy[s] = result.stage_energy[s];
    out.energy = result.energy;
    out.iterations = static_cast<uint32_t>(result.iterations);
    return Status::Ok();
  });
  out.status = status.code;
  std::strncpy(out.message, status.message.c_str(), sizeof out.message - 1);
  out.milliseconds = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace roam::capi
