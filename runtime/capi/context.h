// The object behind roam_context*: the host's allocator and logger, the last error text
// and the tables of everything the context owns. No state lives outside it.
#pragma once
#include <memory>
#include <memory_resource>
#include <string>
#include <vector>

#include "capi/goal_service.h"
#include "capi/handle_pool.h"
#include "control/character_step.h"
#include "control/interaction.h"
#include "retarget/host_rig.h"
#include "common/status.h"
#include "motion/clip.h"
#include "roam.h"

namespace roam::capi {

// Routes every long-lived allocation of a context through the host's allocator.
class HostMemoryResource final : public std::pmr::memory_resource {
 public:
  explicit HostMemoryResource(const roam_allocator& allocator) : allocator_(allocator) {}

 private:
  void* do_allocate(size_t bytes, size_t alignment) override;
  void do_deallocate(void* ptr, size_t bytes, size_t alignment) override;
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }
  roam_allocator allocator_;
};

// A retargeted clip as the context stores it: canonical skeleton, flat pmr arrays.
struct StoredClip {
  explicit StoredClip(std::pmr::memory_resource* memory) : root_translations(memory), local_rotations(memory) {}
  float fps = 0;
  uint32_t frame_count = 0;
  roam_clip_info info{};
  std::pmr::vector<math::Vec3> root_translations;
  std::pmr::vector<math::Quat> local_rotations;  // frame-major, canonical joints
};

// A character's host rig and the buffers its poses are built in (sized at creation).
struct HostCharacter {
  HostRig rig;
  HostRootMotion root;
  math::Vec3 previous_offset = math::Vec3::Zero();
  std::vector<math::Quat> local, world;
  std::vector<math::Vec3> positions;
  std::vector<float> pose_rotations, pose_positions;
};

// An animated character as the context stores it: the runtime state, the high-level
// interaction, the pose the host sees (interpolated between the last two network frames)
// and the host's callbacks. Fixed size: stepping never allocates.
struct StoredCharacter {
  control::CharacterState state;
  control::Interaction interaction;
  bool interacting = false;
  std::array<math::Vec3, kCanonicalJointCount> previous_positions{}, shown_positions{};
  std::array<math::Quat, kCanonicalJointCount> previous_rotations{}, shown_rotations{};
  std::array<float, kCanonicalJointCount * 4> pose_rotations{};  // the callback's roam_pose buffers
  std::array<float, kCanonicalJointCount * 3> pose_positions{};
  std::unique_ptr<HostCharacter> host;  // null: poses on the canonical skeleton
  roam_character_pose_callback pose_callback = nullptr;
  roam_character_event_callback event_callback = nullptr;
  void* user_data = nullptr;
  uint32_t id = 0;
};

// The animation side: the motion network and what stepping every character needs.
struct Animation {
  lnsm::LnsmModel model;
  control::CharacterStepBuffers buffers;
  std::vector<control::CharacterState*> batch;  // capacity max_characters, filled per frame
  std::vector<StoredCharacter*> batch_owners;
  std::vector<uint32_t> events;                 // per batch entry, this frame's interaction events
  float accumulator = 0.0f;                     // seconds not yet stepped
};

}  // namespace roam::capi

struct roam_context {
  explicit roam_context(const roam_context_desc& desc);

  roam::capi::HostMemoryResource memory;
  roam_logger logger;
  std::pmr::string last_error;
  roam::capi::HandlePool<roam::capi::StoredClip> clips;

  // The goal-pose side; empty without a bundle. Models and pairs are immutable once
  // loaded, shared with the workers through const pointers. (They live on the C++ heap, not
  // the host allocator: docs/abi.md "Memory".)
  std::unique_ptr<roam::ndf::NdfModel> ndf;
  roam::gps::JointLimits joint_limits;
  roam::capi::HandlePool<std::shared_ptr<const roam::capi::StoredObject>> objects;
  roam::capi::HandlePool<std::shared_ptr<const roam::capi::StoredReference>> references;
  std::vector<uint32_t> reference_order;  // ids, oldest first; the newest match wins
  uint32_t worker_threads = 1, max_pending_goals = 64, max_goal_tickets = 256;
  roam::capi::HandlePool<roam::capi::StoredCharacter> characters;
  std::unique_ptr<roam::capi::Animation> animation;  // empty when the bundle has no l-NSM
  std::unique_ptr<roam::capi::GoalService> goals;  // last: destroyed first, joining its workers

  // Records the error text, logs it, and returns its code: `return ctx->Fail(...)`.
  roam_result Fail(roam_result code, roam_log_item item, const std::string& message);
  roam_result Fail(const roam::Status& status, roam_log_item item) { return Fail(status.code, item, status.message); }
  void Log(roam_log_level level, roam_log_item item, const std::string& message) const;
};

namespace roam::capi {
// Checks a desc/out struct pointer and its struct_size; on failure records the error.
roam_result CheckStruct(roam_context* ctx, const void* ptr, uint32_t struct_size, size_t expected, const char* what);

// Error helpers shared by the ABI files: record the message and return the code.
roam_result Invalid(roam_context* ctx, const std::string& message);
roam_result StaleHandle(roam_context* ctx, const char* what, uint32_t id);
roam_result NoModels(roam_context* ctx, const char* function);

// Sizes the step buffers for `max_characters` (with the model already loaded).
Status PrepareAnimation(uint32_t max_characters, Animation* animation);

// Reads the bundle named by the desc into the context (NDF model, built-in pairs) and
// starts the goal service. Called once by roam_context_create.
Status LoadContextModels(roam_context* ctx, const char* bundle_path);

// Runs `body` and turns anything thrown (allocation failure, a library bug) into a result,
// so no exception ever crosses the C boundary.
template <typename Body>
roam_result Guarded(roam_context* ctx, const char* function, Body&& body) {
  if (ctx == nullptr) return ROAM_ERROR_INVALID_ARGUMENT;
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return ctx->Fail(ROAM_ERROR_OUT_OF_MEMORY, ROAM_LOG_ITEM_GENERIC, std::string(function) + ": out of memory");
  } catch (const std::exception& e) {
    return ctx->Fail(ROAM_ERROR_INTERNAL, ROAM_LOG_ITEM_GENERIC, std::string(function) + ": " + e.what());
  }
}
}  // namespace roam::capi
