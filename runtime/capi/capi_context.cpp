// Context lifetime, versions, result strings and the canonical skeleton query.
#include <cstdlib>
#include <cstring>
#include <new>

#include "capi/context.h"
#include "skeleton/canonical_skeleton.h"

namespace roam::capi {

void* HostMemoryResource::do_allocate(size_t bytes, size_t alignment) {
  void* ptr = allocator_.alloc ? allocator_.alloc(bytes, alignment, allocator_.user_data)
                               : std::aligned_alloc(alignment, (bytes + alignment - 1) / alignment * alignment);
  if (ptr == nullptr) throw std::bad_alloc();  // caught at the ABI boundary
  return ptr;
}

void HostMemoryResource::do_deallocate(void* ptr, size_t, size_t) {
  if (allocator_.free) {
    allocator_.free(ptr, allocator_.user_data);
  } else {
    std::free(ptr);
  }
}

roam_result CheckStruct(roam_context* ctx, const void* ptr, uint32_t struct_size, size_t expected, const char* what) {
  if (ptr == nullptr) return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, std::string(what) + " is NULL");
  if (struct_size != expected) {
    return ctx->Fail(ROAM_ERROR_STRUCT_SIZE, ROAM_LOG_ITEM_INVALID_ARGUMENT,
                     std::string(what) + ".struct_size is " + std::to_string(struct_size) + ", this library expects " +
                         std::to_string(expected) + " (use the roam_*_default() helper of the same header)");
  }
  return ROAM_OK;
}

roam_result Invalid(roam_context* ctx, const std::string& message) {
  return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, message);
}

roam_result StaleHandle(roam_context* ctx, const char* what, uint32_t id) {
  return ctx->Fail(ROAM_ERROR_INVALID_HANDLE, ROAM_LOG_ITEM_STALE_HANDLE,
                   std::string(what) + " handle " + std::to_string(id) + " is zero, destroyed or from another context");
}

roam_result NoModels(roam_context* ctx, const char* function) {
  return ctx->Fail(ROAM_ERROR_UNSUPPORTED, ROAM_LOG_ITEM_GENERIC,
                   std::string(function) + ": the context has no model bundle (set roam_context_desc.bundle_path)");
}

}  // namespace roam::capi

namespace {
constexpr uint32_t kDefaultMaxClips = 64;
constexpr uint32_t kDefaultMaxObjects = 64;
constexpr uint32_t kMaxReferences = 64;
constexpr uint32_t kMaxWorkerThreads = 64;
constexpr uint32_t kMaxHandleSlots = 0xFFFF;
constexpr uint32_t kDefaultMaxCharacters = 64;
constexpr uint32_t kMaxCharacters = 1024;

void LogWith(const roam_logger& logger, roam_log_level level, roam_log_item item, const char* message) {
  if (logger.func) logger.func(level, item, message, logger.user_data);
}
}  // namespace

roam_context::roam_context(const roam_context_desc& desc)
    : memory(desc.allocator),
      logger(desc.logger),
      last_error(&memory),
      clips(desc.max_clips ? desc.max_clips : kDefaultMaxClips, &memory),
      objects(desc.max_objects ? desc.max_objects : kDefaultMaxObjects, &memory),
      references(kMaxReferences, &memory),
      worker_threads(desc.worker_threads ? desc.worker_threads : 1),
      max_pending_goals(desc.max_pending_goals ? desc.max_pending_goals : 64),
      max_goal_tickets(desc.max_goal_tickets ? desc.max_goal_tickets : 256),
      characters(desc.max_characters ? desc.max_characters : kDefaultMaxCharacters, &memory) {}

roam_result roam_context::Fail(roam_result code, roam_log_item item, const std::string& message) {
  last_error.assign(message.begin(), message.end());
  Log(ROAM_LOG_ERROR, item, std::string(roam_result_string(code)) + ": " + message);
  return code;
}

void roam_context::Log(roam_log_level level, roam_log_item item, const std::string& message) const {
  LogWith(logger, level, item, message.c_str());
}

extern "C" {

ROAM_API uint32_t roam_get_version(void) { return ROAM_ABI_VERSION; }

ROAM_API const char* roam_result_string(roam_result result) {
  switch (result) {
    case ROAM_OK: return "ROAM_OK";
    case ROAM_NOT_READY: return "ROAM_NOT_READY: the work is still in progress";
    case ROAM_TIMEOUT: return "ROAM_TIMEOUT: the wait ran out of time";
    case ROAM_ERROR_INVALID_ARGUMENT: return "ROAM_ERROR_INVALID_ARGUMENT: a pointer is NULL or a value is out of range";
    case ROAM_ERROR_STRUCT_SIZE: return "ROAM_ERROR_STRUCT_SIZE: struct_size does not match this library";
    case ROAM_ERROR_VERSION_MISMATCH: return "ROAM_ERROR_VERSION_MISMATCH: header and library ABI versions differ";
    case ROAM_ERROR_OUT_OF_MEMORY: return "ROAM_ERROR_OUT_OF_MEMORY: the allocator returned NULL";
    case ROAM_ERROR_INVALID_HANDLE: return "ROAM_ERROR_INVALID_HANDLE: the handle is zero, foreign or destroyed";
    case ROAM_ERROR_IO: return "ROAM_ERROR_IO: a file could not be opened or written";
    case ROAM_ERROR_PARSE: return "ROAM_ERROR_PARSE: a file is malformed or truncated";
    case ROAM_ERROR_UNSUPPORTED: return "ROAM_ERROR_UNSUPPORTED: this version cannot handle the input";
    case ROAM_ERROR_BUFFER_TOO_SMALL: return "ROAM_ERROR_BUFFER_TOO_SMALL: a caller buffer is too small";
    case ROAM_ERROR_CAPACITY: return "ROAM_ERROR_CAPACITY: a fixed-size table is full";
    case ROAM_ERROR_INTERNAL: return "ROAM_ERROR_INTERNAL: internal error, please report it";
    case ROAM_ERROR_QUEUE_FULL: return "ROAM_ERROR_QUEUE_FULL: the goal queue is full, try again later";
    case ROAM_ERROR_CANCELLED: return "ROAM_ERROR_CANCELLED: the request was cancelled";
    default: return "ROAM_UNKNOWN_RESULT: not a roam_result code";
  }
}

ROAM_API roam_result roam_context_create(const roam_context_desc* desc, roam_context** out_context) {
  if (out_context == nullptr) {
    if (desc) LogWith(desc->logger, ROAM_LOG_ERROR, ROAM_LOG_ITEM_INVALID_ARGUMENT, "roam_context_create: out_context is NULL");
    return ROAM_ERROR_INVALID_ARGUMENT;
  }
  *out_context = nullptr;
  if (desc == nullptr) return ROAM_ERROR_INVALID_ARGUMENT;
  auto reject = [&](roam_result code, const std::string& why) {
    LogWith(desc->logger, ROAM_LOG_ERROR, ROAM_LOG_ITEM_INVALID_ARGUMENT, ("roam_context_create: " + why).c_str());
    return code;
  };
  // The size check comes first: a desc from another header may not even have abi_version here.
  if (desc->struct_size != sizeof(roam_context_desc)) {
    return reject(ROAM_ERROR_STRUCT_SIZE, "desc->struct_size is " + std::to_string(desc->struct_size) + ", expected " +
                                              std::to_string(sizeof(roam_context_desc)));
  }
  const uint32_t lib = roam_get_version();
  if (ROAM_VERSION_MAJOR(desc->abi_version) != ROAM_VERSION_MAJOR(lib) ||
      ROAM_VERSION_MINOR(desc->abi_version) > ROAM_VERSION_MINOR(lib)) {
    return reject(ROAM_ERROR_VERSION_MISMATCH,
                  "header ABI " + std::to_string(ROAM_VERSION_MAJOR(desc->abi_version)) + "." +
                      std::to_string(ROAM_VERSION_MINOR(desc->abi_version)) + " is not served by library " +
                      std::to_string(ROAM_VERSION_MAJOR(lib)) + "." + std::to_string(ROAM_VERSION_MINOR(lib)));
  }
  if ((desc->allocator.alloc == nullptr) != (desc->allocator.free == nullptr)) {
    return reject(ROAM_ERROR_INVALID_ARGUMENT, "allocator.alloc and allocator.free must both be set or both be NULL");
  }
  if (desc->max_clips > kMaxHandleSlots || desc->max_objects > kMaxHandleSlots || desc->max_goal_tickets > kMaxHandleSlots) {
    return reject(ROAM_ERROR_INVALID_ARGUMENT, "max_clips, max_objects and max_goal_tickets must be at most " + std::to_string(kMaxHandleSlots));
  }
  if (desc->max_characters > kMaxCharacters) {
    return reject(ROAM_ERROR_INVALID_ARGUMENT, "max_characters is above " + std::to_string(kMaxCharacters));
  }
  if (desc->worker_threads > kMaxWorkerThreads) {
    return reject(ROAM_ERROR_INVALID_ARGUMENT, "worker_threads is above " + std::to_string(kMaxWorkerThreads));
  }
  roam::capi::HostMemoryResource bootstrap(desc->allocator);
  void* storage = nullptr;
  try {
    storage = bootstrap.allocate(sizeof(roam_context), alignof(roam_context));
    *out_context = new (storage) roam_context(*desc);
  } catch (const std::bad_alloc&) {
    if (storage) bootstrap.deallocate(storage, sizeof(roam_context), alignof(roam_context));
    return reject(ROAM_ERROR_OUT_OF_MEMORY, "the allocator returned NULL");
  }
  if (desc->bundle_path != nullptr) {
    roam::Status loaded;
    try {
      loaded = roam::capi::LoadContextModels(*out_context, desc->bundle_path);
    } catch (const std::exception& e) {
      loaded = roam::Status::Error(ROAM_ERROR_OUT_OF_MEMORY, std::string("loading the bundle: ") + e.what());
    }
    if (!loaded.ok()) {
      roam_context_destroy(*out_context);
      *out_context = nullptr;
      return reject(loaded.code, loaded.message);
    }
  }
  (*out_context)->Log(ROAM_LOG_INFO, ROAM_LOG_ITEM_CONTEXT_CREATED, "context created");
  return ROAM_OK;
}

ROAM_API void roam_context_destroy(roam_context* context) {
  if (context == nullptr) return;
  context->Log(ROAM_LOG_INFO, ROAM_LOG_ITEM_CONTEXT_DESTROYED, "context destroyed");
  roam::capi::HostMemoryResource memory = context->memory;  // outlives the context it frees
  context->~roam_context();
  memory.deallocate(context, sizeof(roam_context), alignof(roam_context));
}

ROAM_API const char* roam_context_last_error(const roam_context* context) {
  return context ? context->last_error.c_str() : "context is NULL";
}

ROAM_API roam_result roam_get_skeleton(roam_context* context, roam_skeleton_info* out_info) {
  if (context == nullptr) return ROAM_ERROR_INVALID_ARGUMENT;
  if (roam_result r = roam::capi::CheckStruct(context, out_info, out_info ? out_info->struct_size : 0,
                                              sizeof(roam_skeleton_info), "out_info");
      r != ROAM_OK) {
    return r;
  }
  const roam::Skeleton& s = roam::CanonicalSkeleton();
  static_assert(roam::kCanonicalJointCount <= ROAM_MAX_JOINTS);
  out_info->joint_count = static_cast<uint32_t>(s.JointCount());
  for (int j = 0; j < s.JointCount(); ++j) {
    out_info->parents[j] = s.parents[j];
    std::strncpy(out_info->names[j], s.joint_names[j].c_str(), ROAM_NAME_CAPACITY - 1);
    out_info->names[j][ROAM_NAME_CAPACITY - 1] = '\0';
    for (int a = 0; a < 3; ++a) out_info->rest_offsets[j][a] = s.rest_offsets[j][a];
  }
  return ROAM_OK;
}

}  // extern "C"
