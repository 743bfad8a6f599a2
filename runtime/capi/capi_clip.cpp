// Motion clips through the C ABI: import + retarget, query, sample, export, destroy.
#include <cmath>
#include <new>

#include "capi/context.h"
#include "io/bvh_export.h"
#include "io/file_io.h"
#include "io/gltf_animation_export.h"
#include "io/motion_file.h"
#include "retarget/retarget.h"
#include "skeleton/canonical_skeleton.h"
#include "skeleton/forward_kinematics.h"

namespace {

using roam::capi::Guarded;
using roam::capi::StoredClip;

StoredClip* FindClip(roam_context* ctx, roam_clip clip, roam_result* result) {
  StoredClip* stored = ctx->clips.Get(clip.id);
  if (stored == nullptr) {
    *result = ctx->Fail(ROAM_ERROR_INVALID_HANDLE, ROAM_LOG_ITEM_STALE_HANDLE,
                        "clip handle " + std::to_string(clip.id) + " is zero, destroyed or from another context");
  }
  return stored;
}

// Rebuilds a roam::Clip on the canonical skeleton from the stored arrays (for export).
roam::Clip ToClip(const StoredClip& stored) {
  roam::Clip clip;
  clip.skeleton = roam::CanonicalSkeleton();
  clip.fps = stored.fps;
  clip.root_translations.assign(stored.root_translations.begin(), stored.root_translations.end());
  clip.local_rotations.assign(stored.local_rotations.begin(), stored.local_rotations.end());
  return clip;
}

}  // namespace

extern "C" {

ROAM_API roam_result roam_clip_load(roam_context* ctx, const roam_clip_desc* desc, roam_clip* out_clip) {
  return Guarded(ctx, "roam_clip_load", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_clip_desc), "desc"); r)
      return r;
    if (out_clip == nullptr) return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "out_clip is NULL");
    out_clip->id = 0;
    if (desc->path == nullptr) return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "desc->path is NULL");
    const float fps = desc->target_fps == 0.0f ? ROAM_RUNTIME_FPS : desc->target_fps;
    if (!(fps > 0.0f && fps <= 1000.0f)) {
      return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "desc->target_fps must be in (0, 1000]");
    }
    roam::MotionFileRequest request;
    request.format = static_cast<roam::MotionFormat>(desc->format);
    if (desc->format < ROAM_MOTION_FORMAT_AUTO || desc->format > ROAM_MOTION_FORMAT_ASF_AMC) {
      return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "desc->format is not a roam_motion_format");
    }
    request.path = desc->path;
    if (desc->asf_path) request.asf_path = desc->asf_path;

    roam::Clip source;
    if (roam::Status s = roam::ImportMotionFile(request, &source); !s.ok()) {
      return ctx->Fail(s, ROAM_LOG_ITEM_FILE_ERROR);  // importers name the file themselves
    }
    roam::Clip canonical;
    roam::RetargetReport report;
    if (roam::Status s = roam::RetargetToCanonical(source, {fps}, &canonical, &report); !s.ok()) {
      return ctx->Fail(s.code, ROAM_LOG_ITEM_FILE_ERROR, request.path + ": " + s.message);
    }

    StoredClip stored(&ctx->memory);
    stored.fps = canonical.fps;
    stored.frame_count = static_cast<uint32_t>(canonical.FrameCount());
    stored.root_translations.assign(canonical.root_translations.begin(), canonical.root_translations.end());
    stored.local_rotations.assign(canonical.local_rotations.begin(), canonical.local_rotations.end());
    stored.info = roam_clip_info_default();
    stored.info.frame_count = stored.frame_count;
    stored.info.fps = stored.fps;
    stored.info.duration_seconds = stored.frame_count > 0 ? (stored.frame_count - 1) / stored.fps : 0.0f;
    stored.info.source_joint_count = static_cast<uint32_t>(source.skeleton.JointCount());
    stored.info.mapped_joint_count = static_cast<uint32_t>(report.mapped_joints);
    stored.info.source_fps = report.source_fps;
    stored.info.source_scale = report.scale;
    const uint32_t id = ctx->clips.Insert(std::move(stored));
    if (id == 0) {
      return ctx->Fail(ROAM_ERROR_CAPACITY, ROAM_LOG_ITEM_GENERIC,
                       "all " + std::to_string(ctx->clips.Capacity()) + " clip slots are in use (roam_context_desc.max_clips)");
    }
    out_clip->id = id;
    ctx->Log(ROAM_LOG_INFO, ROAM_LOG_ITEM_CLIP_LOADED,
             request.path + ": " + std::to_string(report.source_frames) + " frames via the '" + report.map_name + "' joint map");
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_clip_create(roam_context* ctx, const roam_clip_frames_desc* desc, roam_clip* out_clip) {
  return Guarded(ctx, "roam_clip_create", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_clip_frames_desc), "desc"); r)
      return r;
    if (out_clip == nullptr) return roam::capi::Invalid(ctx, "roam_clip_create: out_clip is NULL");
    out_clip->id = 0;
    if (desc->frame_count < 1 || !(desc->fps > 0.0f) || !std::isfinite(desc->fps) || desc->root_translations == nullptr ||
        desc->local_rotations == nullptr)
      return roam::capi::Invalid(ctx, "roam_clip_create: needs frame_count >= 1, fps > 0 and both arrays");
    const uint32_t n = desc->frame_count, joints = roam::kCanonicalJointCount;
    StoredClip stored(&ctx->memory);
    stored.fps = desc->fps;
    stored.frame_count = n;
    stored.root_translations.resize(n);
    stored.local_rotations.resize(static_cast<size_t>(n) * joints);
    for (uint32_t f = 0; f < n; ++f) {
      const float* t = desc->root_translations + 3 * f;
      if (!std::isfinite(t[0] + t[1] + t[2])) return roam::capi::Invalid(ctx, "roam_clip_create: a root translation is not finite");
      stored.root_translations[f] = roam::math::Vec3(t[0], t[1], t[2]);
      for (uint32_t j = 0; j < joints; ++j) {
        const float* q = desc->local_rotations + 4 * (static_cast<size_t>(f) * joints + j);
        const roam::math::Quat r(q[3], q[0], q[1], q[2]);
        if (!std::isfinite(q[0] + q[1] + q[2] + q[3]) || !(r.norm() > 1e-6f))
          return roam::capi::Invalid(ctx, "roam_clip_create: a rotation is not a finite non-zero quaternion");
        stored.local_rotations[static_cast<size_t>(f) * joints + j] = r.normalized();
      }
    }
    stored.info = roam_clip_info_default();
    stored.info.frame_count = n;
    stored.info.fps = stored.fps;
    stored.info.duration_seconds = (n - 1) / stored.fps;
    stored.info.source_joint_count = joints;
    stored.info.mapped_joint_count = joints;
    stored.info.source_fps = stored.fps;
    stored.info.source_scale = 1.0f;
    const uint32_t id = ctx->clips.Insert(std::move(stored));
    if (id == 0) return ctx->Fail(ROAM_ERROR_CAPACITY, ROAM_LOG_ITEM_GENERIC, "roam_clip_create: every clip slot is in use (max_clips)");
    out_clip->id = id;
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_clip_get_info(roam_context* ctx, roam_clip clip, roam_clip_info* out_info) {
  return Guarded(ctx, "roam_clip_get_info", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, out_info, out_info ? out_info->struct_size : 0, sizeof(roam_clip_info), "out_info"); r)
      return r;
    roam_result result = ROAM_OK;
    StoredClip* stored = FindClip(ctx, clip, &result);
    if (stored) *out_info = stored->info;
    return result;
  });
}

ROAM_API roam_result roam_clip_get_pose(roam_context* ctx, roam_clip clip, uint32_t frame, roam_pose* out_pose) {
  return Guarded(ctx, "roam_clip_get_pose", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, out_pose, out_pose ? out_pose->struct_size : 0, sizeof(roam_pose), "out_pose"); r)
      return r;
    roam_result result = ROAM_OK;
    StoredClip* stored = FindClip(ctx, clip, &result);
    if (stored == nullptr) return result;
    if (frame >= stored->frame_count) {
      return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT,
                       "frame " + std::to_string(frame) + " is past the clip's " + std::to_string(stored->frame_count) + " frames");
    }
    constexpr int n = roam::kCanonicalJointCount;
    if (out_pose->joint_capacity < n) {
      return ctx->Fail(ROAM_ERROR_BUFFER_TOO_SMALL, ROAM_LOG_ITEM_INVALID_ARGUMENT,
                       "out_pose->joint_capacity is " + std::to_string(out_pose->joint_capacity) + ", need " + std::to_string(n));
    }
    const roam::math::Quat* local = stored->local_rotations.data() + static_cast<size_t>(frame) * n;
    const roam::math::Vec3& root = stored->root_translations[frame];
    roam::math::Quat world[n];
    roam::math::Vec3 positions[n];
    roam::ForwardKinematicsJob fk{&roam::CanonicalSkeleton(), root, std::span(local, n), {}, world, positions};
    if (!fk.Run()) return ctx->Fail(ROAM_ERROR_INTERNAL, ROAM_LOG_ITEM_GENERIC, "forward kinematics failed");
    out_pose->joint_count = n;
    for (int a = 0; a < 3; ++a) out_pose->root_translation[a] = root[a];
    for (int j = 0; j < n; ++j) {
      if (out_pose->local_rotations) {
        float* q = out_pose->local_rotations + 4 * j;
        q[0] = local[j].x(), q[1] = local[j].y(), q[2] = local[j].z(), q[3] = local[j].w();
      }
      if (out_pose->model_positions) {
        for (int a = 0; a < 3; ++a) out_pose->model_positions[3 * j + a] = positions[j][a];
      }
    }
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_clip_export(roam_context* ctx, roam_clip clip, const roam_export_desc* desc) {
  return Guarded(ctx, "roam_clip_export", [&]() -> roam_result {
    if (roam_result r = roam::capi::CheckStruct(ctx, desc, desc ? desc->struct_size : 0, sizeof(roam_export_desc), "desc"); r)
      return r;
    if (desc->path == nullptr) return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "desc->path is NULL");
    roam_result result = ROAM_OK;
    StoredClip* stored = FindClip(ctx, clip, &result);
    if (stored == nullptr) return result;
    const std::string path = desc->path;
    roam_export_format format = desc->format;
    if (format == ROAM_EXPORT_FORMAT_AUTO) {
      const std::string ext = roam::io::LowercaseExtension(path);
      if (ext == ".gltf" || ext == ".glb") format = ROAM_EXPORT_FORMAT_GLTF;
      else if (ext == ".bvh") format = ROAM_EXPORT_FORMAT_BVH;
      else return ctx->Fail(ROAM_ERROR_UNSUPPORTED, ROAM_LOG_ITEM_INVALID_ARGUMENT, path + ": expected .gltf, .glb or .bvh");
    }
    const roam::Clip canonical = ToClip(*stored);
    roam::Status s;
    if (format == ROAM_EXPORT_FORMAT_GLTF) s = roam::ExportGltfAnimation(canonical, roam::GltfExportOptions{}, path);
    else if (format == ROAM_EXPORT_FORMAT_BVH) s = roam::ExportBvhFile(canonical, path);
    else return ctx->Fail(ROAM_ERROR_INVALID_ARGUMENT, ROAM_LOG_ITEM_INVALID_ARGUMENT, "desc->format is not a roam_export_format");
    if (!s.ok()) return ctx->Fail(s, ROAM_LOG_ITEM_FILE_ERROR);  // exporters name the file
    return ROAM_OK;
  });
}

ROAM_API roam_result roam_clip_destroy(roam_context* ctx, roam_clip clip) {
  return Guarded(ctx, "roam_clip_destroy", [&]() -> roam_result {
    if (!ctx->clips.Erase(clip.id)) {
      return ctx->Fail(ROAM_ERROR_INVALID_HANDLE, ROAM_LOG_ITEM_STALE_HANDLE,
                       "clip handle " + std::to_string(clip.id) + " is zero, destroyed or from another context");
    }
    return ROAM_OK;
  });
}

}  // extern "C"
