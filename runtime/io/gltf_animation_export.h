// glTF 2.0 export of a clip, so any viewer (three.js, Blender, a browser) can play what the
// SDK produced: one node per joint, one animation, and a capsule body per bone parented to
// the bone's joint node, so the body moves with the skeleton without skinning.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "geometry/mesh.h"
#include "motion/clip.h"

namespace roam {

struct GltfExportOptions {
  float capsule_radius = 0.04f;  // metres; a bone's capsule is never wider than half its length
  int capsule_segments = 12;     // vertices around each capsule (3..256)
  bool include_body = true;      // false: joints and animation only
  std::string animation_name = "clip";
  // Optional static mesh (the seat a goal pose sits on), written as the root node "object"
  // after the capsule nodes, in world coordinates. Not owned; must outlive the call.
  const TriangleMesh* scene_mesh = nullptr;
};

// Layout of the file, which readers and tests can rely on:
// - node i is joint i, named exactly skeleton.joint_names[i], children as in the skeleton,
//   rest translation = rest offset (joint 0: the clip's first root translation), rest
//   rotation identity; scene roots are the joints without a parent;
// - nodes after the joints are capsule nodes "body_<child joint>", children of the bone's
//   parent joint, each with its own mesh (POSITION, NORMAL, u16 indices, one material);
// - animation 0: all channels share one time accessor (frame / fps, LINEAR); a rotation
//   channel on every joint that is not an end site (quaternions made hemisphere-continuous
//   so a slerp never takes the long way), a translation channel on joint 0, and on every
//   other joint whose per-frame local translation ever leaves its rest offset.
// ROAM_ERROR_INVALID_ARGUMENT for an inconsistent clip (sizes, parents, no frames, fps) or
// non-finite values; ROAM_ERROR_UNSUPPORTED for an unknown extension; ROAM_ERROR_IO when
// the file cannot be written.
Status ExportGltfAnimation(const Clip& clip, const GltfExportOptions& options, const std::string& path);

// The same file in memory: binary = true gives .glb bytes, false .gltf JSON text with the
// buffer embedded as a base64 data URI.
Status EncodeGltfAnimation(const Clip& clip, const GltfExportOptions& options, bool binary, std::vector<uint8_t>* bytes);

}  // namespace roam
