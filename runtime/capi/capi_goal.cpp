// Objects, reference pairs and the asynchronous goal-pose service through the C ABI.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "bundle/bundle_io.h"
#include "capi/context.h"
#include "geometry/surface_sampling.h"
#include "io/file_io.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_mesh_import.h"
#include "math/rotation.h"
#include "ndf/ndf_bundle.h"
#include "ndf/ndf_encoder.h"

namespace roam::capi {
namespace {

using math::Vec3;

constexpr uint32_t kDefaultSampleCount = 2000;

// A C host may store any int in an enum field; in C++ loading a value outside the enum's
// range through the enum type is undefined behaviour (UBSan: "load of value 7, which is not a
// valid value for type 'roam_action'", found by tests/fuzz/fuzz_goal_submit.cpp). Checks read
// the field's bytes as its underlying integer; only a checked value is used as the enum.
template <typename Enum>
int64_t RawEnum(const Enum& field) {
  std::underlying_type_t<Enum> value;
  std::memcpy(&value, &field, sizeof value);
  return static_cast<int64_t>(value);
}

// The candidate pairs of a request: for a category, its newest pair (else the action's
// newest); for ROAM_SEAT_ANY, the newest pair of every category of the action.
std::vector<std::shared_ptr<const StoredReference>> PickReferences(roam_context* ctx, roam_action action, roam_seat_category category) {
  const gps::GoalAction want = action == ROAM_ACTION_LIE ? gps::GoalAction::kLie : gps::GoalAction::kSit;
  std::vector<std::shared_ptr<const StoredReference>> picked, fallback;
  for (auto it = ctx->reference_order.rbegin(); it != ctx->reference_order.rend(); ++it) {
    const std::shared_ptr<const StoredReference>* ref = ctx->references.Get(*it);
    if (ref == nullptr || (*ref)->source.action != want) continue;
    if (fallback.empty()) fallback.push_back(*ref);
    const bool seen = std::any_of(picked.begin(), picked.end(), [&](const auto& p) { return p->category == (*ref)->category; });
    if ((category == ROAM_SEAT_ANY || (*ref)->category == category) && !seen) picked.push_back(*ref);
  }
  return picked.empty() ? fallback : picked;
}

roam_seat_category CategoryOf(const std::string& word) {
  if (word == "chair") return ROAM_SEAT_CHAIR;
  if (word == "sofa") return ROAM_SEAT_SOFA;
  if (word == "stool") return ROAM_SEAT_STOOL;
  return ROAM_SEAT_ANY;
}

Status AddReference(roam_context* ctx, gps::GoalReference source, roam_seat_category category, uint32_t* id) {
  auto stored = std::make_shared<StoredReference>();
  stored->category = category;
  auto prepared = std::make_shared<gps::PreparedReference>();
  ROAM_RETURN_IF_ERROR(gps::PrepareReference(*ctx->ndf, source, ctx->joint_limits, gps::SpdQueryOptions{}, prepared.get()));
  stored->source = std::move(source);
  stored->prepared = std::move(prepared);
  const uint32_t handle = ctx->references.Insert(std::move(stored));
  if (handle == 0) return Status::Error(ROAM_ERROR_CAPACITY, "the context already holds 64 reference pairs");
  ctx->reference_order.push_back(handle);
  if (id) *id = handle;
  return Status::Ok();
}

// Copies the desc's points (or samples its mesh), then places them in the world.
roam_result ReadObjectPoints(roam_context* ctx, const roam_object_desc& desc, StoredObject* object) {
  if ((desc.points == nullptr) == (desc.mesh_path == nullptr)) return Invalid(ctx, "roam_object_create: set exactly one of points and mesh_path");
  if (!std::isfinite(desc.yaw) || !std::isfinite(desc.translation[0]) || !std::isfinite(desc.translation[1]) ||
      !std::isfinite(desc.translation[2])) {
    return Invalid(ctx, "roam_object_create: yaw and translation must be finite");
  }
  if (desc.points != nullptr) {
    if (desc.point_count < ROAM_OBJECT_MIN_POINTS || desc.point_count > ROAM_OBJECT_MAX_POINTS) {
      return Invalid(ctx, "roam_object_create: point_count is " + std::to_string(desc.point_count) + ", expected 64..1000000");
    }
    const uint32_t stride = desc.point_stride ? desc.point_stride : 3 * sizeof(float);
    if (stride < 3 * sizeof(float) || stride % alignof(float) != 0) {
      return Invalid(ctx, "roam_object_create: point_stride must be 0 or a multiple of 4 that is at least 12");
    }
    object->cloud.resize(desc.point_count);
    const auto* bytes = reinterpret_cast<const unsigned char*>(desc.points);
    for (uint32_t i = 0; i < desc.point_count; ++i) {
      float xyz[3];
      std::memcpy(xyz, bytes + static_cast<size_t>(i) * stride, sizeof xyz);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        return Invalid(ctx, "roam_object_create: point " + std::to_string(i) + " is not finite");
      }
      object->cloud[i] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
  } else {
    if (desc.sample_count > ROAM_OBJECT_MAX_POINTS || (desc.sample_count != 0 && desc.sample_count < ROAM_OBJECT_MIN_POINTS)) {
      return Invalid(ctx, "roam_object_create: sample_count must be 0 or 64..1000000");
    }
    if (Status s = ImportMeshFile(desc.mesh_path, &object->mesh); !s.ok()) return ctx->Fail(s, ROAM_LOG_ITEM_FILE_ERROR);
    SurfaceSamplingOptions sampling;
    sampling.count = static_cast<int>(desc.sample_count ? desc.sample_count : kDefaultSampleCount);
    sampling.seed = desc.sample_seed ? desc.sample_seed : 1;
    PointCloud cloud;
    if (Status s = SampleSurface(object->mesh, sampling, &cloud); !s.ok()) return ctx->Fail(s, ROAM_LOG_ITEM_INVALID_ARGUMENT);
    object->cloud = std::move(cloud.points);
  }
  const Eigen::AngleAxisf turn(desc.yaw, Vec3::UnitY());
  const Vec3 shift(desc.translation[0], desc.translation[1], desc.translation[2]);
  for (Vec3& p : object->cloud) p = turn * p + shift;
  for (Vec3& p : object->mesh.positions) p = turn * p + shift;
  return ROAM_OK;
}

// The service reports a bad ticket as ROAM_ERROR_INVALID_HANDLE; give it a message.
roam_result FinishQuery(roam_context* ctx, roam_goal_ticket ticket, roam_result r) {
  if (r == ROAM_ERROR_INVALID_HANDLE) return StaleHandle(ctx, "goal ticket", ticket.id);
  return r;
}

gps::SpdPose PoseFromResult(const roam_goal_result& result) {
  std::array<math::Quat, kCanonicalJointCount> local;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const float* q = result.local_rotations[j];
    local[j] = math::Quat(q[3], q[0], q[1], q[2]).normalized();
  }
  return gps::SpdPose::FromLocal(Vec3(result.root_translation[0], result.root_translation[1], result.root_translation[2]), local);
}

}  // namespace

Status LoadContextModels(roam_context* ctx, const char* bundle_path) {
  bundle::ModelBundle bundle;
  ROAM_RETURN_IF_ERROR(bundle::ReadBundleFile(bundle_path, &bundle));
  const bundle::ModelData* ndf_data = nullptr;
  ROAM_RETURN_IF_ERROR(bundle.GetModelByKind("ndf", &ndf_data));
  auto model = std::make_unique<ndf::NdfModel>();
  ROAM_RETURN_IF_ERROR(ndf::LoadNdfModel(*ndf_data, model.get()));
  ctx->ndf = std::move(model);
  if (const bundle::ModelData* refs_data = bundle.FindModelByKind(gps::kGoalReferencesKind)) {
    gps::GoalReferenceSet set;
    ROAM_RETURN_IF_ERROR(gps::LoadGoalReferences(*refs_data, &set));
    ctx->joint_limits = set.limits;
    for (gps::GoalReference& ref : set.references) {
      const roam_seat_category category = CategoryOf(ref.category);
      ROAM_RETURN_IF_ERROR(AddReference(ctx, std::move(ref), category, nullptr));
    }
  }
  ctx->goals = std::make_unique<GoalService>(ctx->ndf.get(), ctx->worker_threads, ctx->max_pending_goals, ctx->max_goal_tickets);
  if (const bundle::ModelData* lnsm_data = bundle.FindModelByKind("lnsm")) {
    auto animation = std::make_unique<Animation>();
    ROAM_RETURN_IF_ERROR(lnsm::LoadLnsmModel(*lnsm_data, &animation->model));
    ROAM_RETURN_IF_ERROR(PrepareAnimation(ctx->characters.Capacity(), animation.get()));
    ctx->animation = std::move(animation);
  }
  return Status::Ok();
}

}  // namespace roam::capi

using roam::capi::Guarded;

extern "C" {

ROAM_API roam_result roam_object_create(roam_context* ctx, const roam_object_desc* desc, roam_object* out_object) {
  return Guarded(ctx, "roam_object_create", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_object_desc), "desc"); r) return r;
    if (out_object == nullptr) return roam::capi::Invalid(ctx, "roam_object_create: out_object is NULL");
    out_object->id = 0;
    if (!ctx->ndf) return roam::capi::NoModels(ctx, "roam_object_create");
    auto object = std::make_shared<roam::capi::StoredObject>();
    if (roam_result r = roam::capi::ReadObjectPoints(ctx, *desc, object.get()); r != ROAM_OK) return r;
    if (roam::Status s = roam::ndf::EncodeCloud(*ctx->ndf, object->cloud, &object->latent); !s.ok()) {
      return ctx->Fail(s, ROAM_LOG_ITEM_INVALID_ARGUMENT);
    }
    const uint32_t id = ctx->objects.Insert(std::move(object));
    if (id == 0) return ctx->Fail(ROAM_ERROR_CAPACITY, ROAM_LOG_ITEM_GENERIC, "roam_object_create: max_objects objects are alive");
    out_object->id = id;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_object_destroy(roam_context* ctx, roam_object object) {
  return Guarded(ctx, "roam_object_destroy", [&]() -> roam_result {
    if (!ctx->objects.Erase(object.id)) return roam::capi::StaleHandle(ctx, "object", object.id);
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_goal_reference_create(roam_context* ctx, const roam_goal_reference_desc* desc,
                                                roam_goal_reference* out_reference) {
  return Guarded(ctx, "roam_goal_reference_create", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_goal_reference_desc), "desc"); r)
      return r;
    if (out_reference == nullptr) return roam::capi::Invalid(ctx, "roam_goal_reference_create: out_reference is NULL");
    out_reference->id = 0;
    if (!ctx->ndf) return roam::capi::NoModels(ctx, "roam_goal_reference_create");
    const int64_t raw_action = roam::capi::RawEnum(desc->action), raw_category = roam::capi::RawEnum(desc->category);
    if (raw_action != ROAM_ACTION_SIT && raw_action != ROAM_ACTION_LIE) return roam::capi::Invalid(ctx, "desc->action is not a roam_action");
    if (raw_category < ROAM_SEAT_ANY || raw_category > ROAM_SEAT_STOOL) return roam::capi::Invalid(ctx, "desc->category is not a roam_seat_category");
    if (desc->local_rotations == nullptr) return roam::capi::Invalid(ctx, "desc->local_rotations is NULL");
    const std::shared_ptr<const roam::capi::StoredObject>* object = ctx->objects.Get(desc->object.id);
    if (object == nullptr) return roam::capi::StaleHandle(ctx, "object", desc->object.id);
    std::array<roam::math::Quat, roam::kCanonicalJointCount> local;
    for (int j = 0; j < roam::kCanonicalJointCount; ++j) {
      const float* q = desc->local_rotations + 4 * j;
      const roam::math::Quat quat(q[3], q[0], q[1], q[2]);
      if (!quat.coeffs().allFinite() || quat.norm() < 1e-3f) return roam::capi::Invalid(ctx, "desc->local_rotations holds a zero or non-finite quaternion");
      local[j] = quat.normalized();
    }
    const roam::math::Vec3 root(desc->root_translation[0], desc->root_translation[1], desc->root_translation[2]);
    if (!root.allFinite()) return roam::capi::Invalid(ctx, "desc->root_translation is not finite");
    roam::gps::GoalReference ref;
    ref.name = desc->name ? desc->name : "host_reference";
    ref.action = desc->action == ROAM_ACTION_LIE ? roam::gps::GoalAction::kLie : roam::gps::GoalAction::kSit;
    ref.category = desc->category == ROAM_SEAT_SOFA ? "sofa" : desc->category == ROAM_SEAT_CHAIR ? "chair" : desc->category == ROAM_SEAT_STOOL ? "stool" : "any";
    ref.pose = roam::gps::SpdPose::FromLocal(root, local);
    ref.cloud = (*object)->cloud;
    uint32_t id = 0;
    if (roam::Status s = roam::capi::AddReference(ctx, std::move(ref), desc->category, &id); !s.ok()) {
      return ctx->Fail(s, ROAM_LOG_ITEM_INVALID_ARGUMENT);
    }
    out_reference->id = id;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_goal_submit(roam_context* ctx, const roam_goal_desc* desc, roam_goal_ticket* out_ticket) {
  return Guarded(ctx, "roam_goal_submit", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_goal_desc), "desc"); r) return r;
    if (out_ticket == nullptr) return roam::capi::Invalid(ctx, "roam_goal_submit: out_ticket is NULL");
    out_ticket->id = 0;
    if (!ctx->goals) return roam::capi::NoModels(ctx, "roam_goal_submit");
    const int64_t raw_action = roam::capi::RawEnum(desc->action), raw_category = roam::capi::RawEnum(desc->category);
    if (raw_action != 0 && raw_action != ROAM_ACTION_SIT && raw_action != ROAM_ACTION_LIE) return roam::capi::Invalid(ctx, "desc->action is not a roam_action");
    if (raw_category < ROAM_SEAT_ANY || raw_category > ROAM_SEAT_STOOL) return roam::capi::Invalid(ctx, "desc->category is not a roam_seat_category");
    const roam_action action = raw_action == ROAM_ACTION_LIE ? ROAM_ACTION_LIE : ROAM_ACTION_SIT;  // 0: SIT
    if (desc->yaw_starts > 64) return roam::capi::Invalid(ctx, "desc->yaw_starts is above 64");
    if (desc->threads > 64) return roam::capi::Invalid(ctx, "desc->threads is above 64");
    const std::shared_ptr<const roam::capi::StoredObject>* object = ctx->objects.Get(desc->object.id);
    if (object == nullptr) return roam::capi::StaleHandle(ctx, "object", desc->object.id);
    auto request = std::make_shared<roam::capi::GoalRequest>();
    request->object = *object;
    if (desc->reference.id != 0) {
      const std::shared_ptr<const roam::capi::StoredReference>* ref = ctx->references.Get(desc->reference.id);
      if (ref == nullptr) return roam::capi::StaleHandle(ctx, "reference", desc->reference.id);
      request->references = {*ref};
    } else {
      request->references = roam::capi::PickReferences(ctx, action, desc->category);
      if (request->references.empty()) {
        return ctx->Fail(ROAM_ERROR_UNSUPPORTED, ROAM_LOG_ITEM_GENERIC,
                         std::string("roam_goal_submit: no reference pair for action ") + (action == ROAM_ACTION_LIE ? "lie" : "sit"));
      }
    }
    request->action = action;
    request->seed = desc->seed ? desc->seed : 1;
    request->yaw_starts = desc->yaw_starts ? static_cast<int>(desc->yaw_starts) : roam::gps::kDefaultYawStarts;
    request->threads = desc->threads ? static_cast<int>(desc->threads) : 1;
    request->callback = desc->callback;
    request->user_data = desc->user_data;
    uint32_t ticket = 0;
    const roam_result r = ctx->goals->Submit(std::move(request), &ticket);
    if (r == ROAM_ERROR_QUEUE_FULL) {
      return ctx->Fail(r, ROAM_LOG_ITEM_GENERIC, "roam_goal_submit: max_pending_goals requests are queued or running");
    }
    if (r == ROAM_ERROR_CAPACITY) {
      return ctx->Fail(r, ROAM_LOG_ITEM_GENERIC, "roam_goal_submit: max_goal_tickets tickets are unreleased (call roam_goal_release)");
    }
    out_ticket->id = ticket;
    return r;
  });
}

ROAM_API roam_result roam_goal_poll(roam_context* ctx, roam_goal_ticket ticket, roam_goal_result* out_result) {
  return Guarded(ctx, "roam_goal_poll", [&]() -> roam_result {
    if (!ctx->goals) return roam::capi::NoModels(ctx, "roam_goal_poll");
    if (out_result != nullptr && out_result->struct_size != sizeof(roam_goal_result)) {
      return roam::capi::CheckStruct(ctx, out_result, out_result->struct_size, sizeof(roam_goal_result), "out_result");
    }
    return roam::capi::FinishQuery(ctx, ticket, ctx->goals->Poll(ticket.id, out_result));
  });
}

ROAM_API roam_result roam_goal_wait(roam_context* ctx, roam_goal_ticket ticket, uint32_t timeout_ms, roam_goal_result* out_result) {
  return Guarded(ctx, "roam_goal_wait", [&]() -> roam_result {
    if (!ctx->goals) return roam::capi::NoModels(ctx, "roam_goal_wait");
    if (out_result != nullptr && out_result->struct_size != sizeof(roam_goal_result)) {
      return roam::capi::CheckStruct(ctx, out_result, out_result->struct_size, sizeof(roam_goal_result), "out_result");
    }
    return roam::capi::FinishQuery(ctx, ticket, ctx->goals->Wait(ticket.id, timeout_ms, out_result));
  });
}

ROAM_API roam_result roam_goal_cancel(roam_context* ctx, roam_goal_ticket ticket) {
  return Guarded(ctx, "roam_goal_cancel", [&]() -> roam_result {
    if (!ctx->goals) return roam::capi::NoModels(ctx, "roam_goal_cancel");
    return roam::capi::FinishQuery(ctx, ticket, ctx->goals->Cancel(ticket.id));
  });
}

ROAM_API roam_result roam_goal_release(roam_context* ctx, roam_goal_ticket ticket) {
  return Guarded(ctx, "roam_goal_release", [&]() -> roam_result {
    if (!ctx->goals) return roam::capi::NoModels(ctx, "roam_goal_release");
    return roam::capi::FinishQuery(ctx, ticket, ctx->goals->Release(ticket.id));
  });
}

ROAM_API roam_result roam_pump(roam_context* ctx, uint32_t max_callbacks, uint32_t* out_fired) {
  return Guarded(ctx, "roam_pump", [&]() -> roam_result {
    const uint32_t fired = ctx->goals ? ctx->goals->Pump(max_callbacks) : 0;
    if (out_fired) *out_fired = fired;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_goal_export(roam_context* ctx, const roam_goal_result* result, roam_object object, const roam_export_desc* desc) {
  return Guarded(ctx, "roam_goal_export", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_export_desc), "desc"); r) return r;
    if (roam_result r = roam::capi::CheckStruct(ctx, result, result ? result->struct_size : 0, sizeof(roam_goal_result), "result"); r) return r;
    if (desc->path == nullptr) return roam::capi::Invalid(ctx, "desc->path is NULL");
    if (result->status != ROAM_OK || result->joint_count != roam::kCanonicalJointCount) {
      return roam::capi::Invalid(ctx, "roam_goal_export: result is not a finished goal pose");
    }
    if (roam::capi::RawEnum(desc->format) == ROAM_EXPORT_FORMAT_BVH) return ctx->Fail(ROAM_ERROR_UNSUPPORTED, ROAM_LOG_ITEM_INVALID_ARGUMENT, "roam_goal_export writes glTF only");
    const std::shared_ptr<const roam::capi::StoredObject>* stored = nullptr;
    if (object.id != 0) {
      stored = ctx->objects.Get(object.id);
      if (stored == nullptr) return roam::capi::StaleHandle(ctx, "object", object.id);
    }
    const roam::Clip still = roam::gps::SpdPoseClip(roam::capi::PoseFromResult(*result));
    roam::GltfExportOptions options;
    options.animation_name = "goal_pose";
    if (stored != nullptr && !(*stored)->mesh.positions.empty()) options.scene_mesh = &(*stored)->mesh;
    if (roam::Status s = roam::ExportGltfAnimation(still, options, desc->path); !s.ok()) return ctx->Fail(s, ROAM_LOG_ITEM_FILE_ERROR);
    return ROAM_OK;
  });
}

}  // extern "C"
