#include "io/gltf_animation_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include "io/file_io.h"
#include "geometry/capsule_mesh.h"
#include "math/rotation.h"

namespace roam {
namespace {

constexpr int kArrayBuffer = 34962;         // bufferView target for vertex attributes
constexpr int kElementArrayBuffer = 34963;  // bufferView target for indices
// A joint translation that never moves further than this from its rest offset needs no
// channel (BVH files write position channels on every joint, mostly constant).
constexpr float kStaticTranslationTolerance = 1e-6f;

Status Invalid(const std::string& what) {
  return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "glTF export: " + what);
}

// nlohmann::json (inside tinygltf) throws when it dumps invalid UTF-8; refuse it up front.
bool IsValidUtf8(const std::string& text) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return false;
    }
    i += length;
  }
  return true;
}

Status ValidateClip(const Clip& clip) {
  const Skeleton& skeleton = clip.skeleton;
  const int joints = skeleton.JointCount();
  if (joints < 1) return Invalid("skeleton has no joints");
  if (static_cast<int>(skeleton.joint_names.size()) != joints || static_cast<int>(skeleton.rest_offsets.size()) != joints ||
      static_cast<int>(skeleton.is_end_site.size()) != joints) {
    return Invalid("skeleton arrays have different sizes");
  }
  if (skeleton.parents[0] != -1) return Invalid("joint 0 must be a root");
  for (int j = 0; j < joints; ++j) {
    if (skeleton.parents[j] < -1 || skeleton.parents[j] >= j) {
      return Invalid("joint " + std::to_string(j) + " has parent " + std::to_string(skeleton.parents[j]) + " (must be -1 or < " +
                     std::to_string(j) + ")");
    }
    if (!skeleton.rest_offsets[j].allFinite()) return Invalid("rest offset of joint " + std::to_string(j) + " is not finite");
    if (!IsValidUtf8(skeleton.joint_names[j])) return Invalid("name of joint " + std::to_string(j) + " is not valid UTF-8");
  }
  const int frames = clip.FrameCount();
  if (frames < 1) return Invalid("clip has no frames");
  if (!(clip.fps > 0.0f) || !std::isfinite(clip.fps)) return Invalid("fps must be positive and finite");
  if (frames > (1 << 24)) return Invalid("more than 2^24 frames (float timestamps would repeat)");
  if (clip.local_rotations.size() != static_cast<size_t>(frames) * joints) return Invalid("local_rotations size is not frames * joints");
  if (clip.HasLocalTranslations() && clip.local_translations.size() != static_cast<size_t>(frames) * joints) {
    return Invalid("local_translations size is not frames * joints");
  }
  for (const math::Vec3& t : clip.root_translations) {
    if (!t.allFinite()) return Invalid("a root translation is not finite");
  }
  for (const math::Quat& q : clip.local_rotations) {
    if (!q.coeffs().allFinite() || q.norm() < 1e-6f) return Invalid("a rotation is not finite or has zero norm");
  }
  for (const math::Vec3& t : clip.local_translations) {
    if (!t.allFinite()) return Invalid("a local translation is not finite");
  }
  return Status::Ok();
}

// Accumulates the model and its single buffer; one bufferView per accessor keeps every
// view free of byteStride rules and every accessor offset at 0.
class GltfBuilder {
 public:
  GltfBuilder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "ROAM SDK";
    model_.buffers.emplace_back();
  }

  int AddFloats(const std::vector<float>& values, int type, int components, int target, bool with_bounds) {
    const size_t count = values.size() / components;
    std::vector<double> min, max;
    if (with_bounds) {  // min/max of each component, as float values so they match the data exactly
      min.assign(components, std::numeric_limits<double>::infinity());
      max.assign(components, -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < values.size(); ++i) {
        min[i % components] = std::min(min[i % components], static_cast<double>(values[i]));
        max[i % components] = std::max(max[i % components], static_cast<double>(values[i]));
      }
    }
    return AddAccessor(values.data(), values.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, target,
                       std::move(min), std::move(max));
  }

  int AddIndices(const std::vector<uint16_t>& indices) {
    return AddAccessor(indices.data(), indices.size() * sizeof(uint16_t), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_TYPE_SCALAR, indices.size(), kElementArrayBuffer, {}, {});
  }
  int AddIndices(const std::vector<uint32_t>& indices) {
    return AddAccessor(indices.data(), indices.size() * sizeof(uint32_t), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                       TINYGLTF_TYPE_SCALAR, indices.size(), kElementArrayBuffer, {}, {});
  }

  tinygltf::Model& model() { return model_; }

 private:
  int AddAccessor(const void* bytes, size_t byte_count, int component_type, int type, size_t count, int target,
                  std::vector<double> min, std::vector<double> max) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) & ~size_t{3}, 0);  // 4-byte alignment for every view
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = byte_count;
    view.target = target;
    data.resize(data.size() + byte_count);
    std::memcpy(data.data() + view.byteOffset, bytes, byte_count);
    model_.bufferViews.push_back(view);

    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    accessor.byteOffset = 0;
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = count;
    accessor.minValues = std::move(min);
    accessor.maxValues = std::move(max);
    model_.accessors.push_back(std::move(accessor));
    return static_cast<int>(model_.accessors.size() - 1);
  }

  tinygltf::Model model_;
};

std::vector<double> ToDoubles(const math::Vec3& v) { return {v.x(), v.y(), v.z()}; }

void AddJointNodes(const Clip& clip, tinygltf::Model* model) {
  const Skeleton& skeleton = clip.skeleton;
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    tinygltf::Node node;
    node.name = skeleton.joint_names[j];
    node.translation = ToDoubles(j == 0 ? clip.root_translations[0] : skeleton.rest_offsets[j]);
    model->nodes.push_back(std::move(node));
  }
  tinygltf::Scene scene;
  scene.name = "roam";
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    if (skeleton.parents[j] < 0) scene.nodes.push_back(j);
    else model->nodes[skeleton.parents[j]].children.push_back(j);
  }
  model->scenes.push_back(std::move(scene));
  model->defaultScene = 0;
}

// A non-metallic PBR material; returns its index.
int AddMaterial(tinygltf::Model* model, const char* name, std::vector<double> colour, double roughness, bool double_sided) {
  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorFactor = std::move(colour);
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = roughness;
  material.doubleSided = double_sided;
  model->materials.push_back(std::move(material));
  return static_cast<int>(model->materials.size() - 1);
}

// One capsule node per bone (parent joint -> joint), in the parent's frame from its origin
// to the joint's rest offset. Bones of (near) zero length get no capsule.
void AddBody(const Skeleton& skeleton, const GltfExportOptions& options, GltfBuilder* builder) {
  tinygltf::Model& model = builder->model();
  AddMaterial(&model, "roam_body", {0.80, 0.55, 0.35, 1.0}, 0.7, false);

  for (int j = 1; j < skeleton.JointCount(); ++j) {
    const int parent = skeleton.parents[j];
    if (parent < 0) continue;
    const math::Vec3 end = skeleton.rest_offsets[j];
    const float length = end.norm();
    if (length < 1e-4f) continue;
    const float radius = std::min(options.capsule_radius, 0.5f * length);
    const TriangleMesh capsule = MakeCapsuleMesh(math::Vec3::Zero(), end, radius, options.capsule_segments);
    if (capsule.positions.empty()) continue;

    std::vector<float> positions, normals;
    for (const math::Vec3& p : capsule.positions) {
      // Exact capsule normal: away from the closest point of the axis segment.
      const float t = std::clamp(p.dot(end) / (length * length), 0.0f, 1.0f);
      const math::Vec3 n = (p - t * end).normalized();
      positions.insert(positions.end(), {p.x(), p.y(), p.z()});
      normals.insert(normals.end(), {n.x(), n.y(), n.z()});
    }
    const std::vector<uint16_t> indices(capsule.indices.begin(), capsule.indices.end());  // < 2^16 vertices by construction

    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = builder->AddFloats(positions, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, true);
    primitive.attributes["NORMAL"] = builder->AddFloats(normals, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, false);
    primitive.indices = builder->AddIndices(indices);
    primitive.material = 0;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = "body_" + skeleton.joint_names[j];
    mesh.primitives.push_back(std::move(primitive));
    model.meshes.push_back(std::move(mesh));

    tinygltf::Node node;
    node.name = "body_" + skeleton.joint_names[j];
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    model.nodes.push_back(std::move(node));
    model.nodes[parent].children.push_back(static_cast<int>(model.nodes.size() - 1));
  }
}

// The static scene mesh (a seat) as a root node "object" with flat-shaded grey triangles:
// three vertices per triangle, so each carries its face normal.
void AddSceneMesh(const TriangleMesh& mesh, GltfBuilder* builder) {
  tinygltf::Model& model = builder->model();
  // Double-sided: seat meshes are unions of parts, not closed shells.
  const int material = AddMaterial(&model, "roam_object", {0.62, 0.64, 0.68, 1.0}, 0.9, true);
  std::vector<float> positions, normals;
  std::vector<uint32_t> indices;
  for (int t = 0; t < mesh.TriangleCount(); ++t) {
    const math::Vec3& a = mesh.positions[mesh.indices[3 * t]];
    const math::Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
    const math::Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
    math::Vec3 n = (b - a).cross(c - a);
    n = n.norm() > 0.0f ? math::Vec3(n.normalized()) : math::Vec3::UnitY();
    for (const math::Vec3* p : {&a, &b, &c}) {
      positions.insert(positions.end(), {p->x(), p->y(), p->z()});
      normals.insert(normals.end(), {n.x(), n.y(), n.z()});
      indices.push_back(static_cast<uint32_t>(indices.size()));
    }
  }
  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = builder->AddFloats(positions, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, true);
  primitive.attributes["NORMAL"] = builder->AddFloats(normals, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, false);
  primitive.indices = builder->AddIndices(indices);
  primitive.material = material;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = "object";
  gltf_mesh.primitives.push_back(std::move(primitive));
  model.meshes.push_back(std::move(gltf_mesh));
  tinygltf::Node node;
  node.name = "object";
  node.mesh = static_cast<int>(model.meshes.size() - 1);
  model.nodes.push_back(std::move(node));
  model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
}

void AddChannel(tinygltf::Animation* animation, int time_accessor, int output_accessor, int node, const char* path) {
  tinygltf::AnimationSampler sampler;
  sampler.input = time_accessor;
  sampler.output = output_accessor;
  sampler.interpolation = "LINEAR";
  animation->samplers.push_back(std::move(sampler));
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation->samplers.size() - 1);
  channel.target_node = node;
  channel.target_path = path;
  animation->channels.push_back(std::move(channel));
}

bool TranslationMoves(const Clip& clip, int joint) {
  const math::Vec3& rest = clip.skeleton.rest_offsets[joint];
  for (int f = 0; f < clip.FrameCount(); ++f) {
    const math::Vec3& t = clip.local_translations[static_cast<size_t>(f) * clip.skeleton.JointCount() + joint];
    if ((t - rest).cwiseAbs().maxCoeff() > kStaticTranslationTolerance) return true;
  }
  return false;
}

void AddAnimation(const Clip& clip, const GltfExportOptions& options, GltfBuilder* builder) {
  const int frames = clip.FrameCount();
  const int joints = clip.skeleton.JointCount();
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(f) / clip.fps;
  const int time_accessor = builder->AddFloats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);  // input needs min/max

  tinygltf::Animation animation;
  animation.name = options.animation_name;
  std::vector<float> values;
  for (int j = 0; j < joints; ++j) {
    if (clip.skeleton.is_end_site[j]) continue;  // end sites have no rotation of their own
    values.clear();
    math::Quat previous = math::Quat::Identity();
    for (int f = 0; f < frames; ++f) {
      const math::Quat q = math::SameHemisphere(clip.Rotation(f, j).normalized(), previous);
      previous = q;
      values.insert(values.end(), {q.x(), q.y(), q.z(), q.w()});  // glTF order (x, y, z, w)
    }
    AddChannel(&animation, time_accessor, builder->AddFloats(values, TINYGLTF_TYPE_VEC4, 4, 0, false), j, "rotation");
  }
  values.clear();
  for (const math::Vec3& t : clip.root_translations) values.insert(values.end(), {t.x(), t.y(), t.z()});
  AddChannel(&animation, time_accessor, builder->AddFloats(values, TINYGLTF_TYPE_VEC3, 3, 0, false), 0, "translation");
  if (clip.HasLocalTranslations()) {
    for (int j = 1; j < joints; ++j) {
      if (!TranslationMoves(clip, j)) continue;
      values.clear();
      for (int f = 0; f < frames; ++f) {
        const math::Vec3& t = clip.local_translations[static_cast<size_t>(f) * joints + j];
        values.insert(values.end(), {t.x(), t.y(), t.z()});
      }
      AddChannel(&animation, time_accessor, builder->AddFloats(values, TINYGLTF_TYPE_VEC3, 3, 0, false), j, "translation");
    }
  }
  builder->model().animations.push_back(std::move(animation));
}


}  // namespace

Status EncodeGltfAnimation(const Clip& clip, const GltfExportOptions& options, bool binary, std::vector<uint8_t>* bytes) {
  if (bytes == nullptr) return Invalid("bytes is null");
  bytes->clear();
  ROAM_RETURN_IF_ERROR(ValidateClip(clip));
  if (!(options.capsule_radius > 0.0f) || !std::isfinite(options.capsule_radius)) {
    return Invalid("capsule_radius must be positive and finite");
  }
  if (!IsValidUtf8(options.animation_name)) return Invalid("animation_name is not valid UTF-8");
  if (const TriangleMesh* m = options.scene_mesh) {
    for (uint32_t i : m->indices) {
      if (i >= m->positions.size()) return Invalid("scene_mesh has an index out of range");
    }
    for (const math::Vec3& p : m->positions) {
      if (!p.allFinite()) return Invalid("scene_mesh has a non-finite vertex");
    }
  }
  try {  // tinygltf's JSON layer allocates and may throw; nothing may escape the runtime
    GltfBuilder builder;
    AddJointNodes(clip, &builder.model());
    if (options.include_body) AddBody(clip.skeleton, options, &builder);
    if (options.scene_mesh != nullptr && options.scene_mesh->TriangleCount() > 0) AddSceneMesh(*options.scene_mesh, &builder);
    AddAnimation(clip, options, &builder);
    if (builder.model().buffers[0].data.size() > std::numeric_limits<uint32_t>::max() - 1024) {
      return Status::Error(ROAM_ERROR_UNSUPPORTED, "glTF export: buffer larger than 4 GiB");
    }
    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&builder.model(), stream, /*prettyPrint=*/false, binary)) {
      return Status::Error(ROAM_ERROR_INTERNAL, "glTF export: tinygltf could not serialise the model");
    }
    const std::string text = stream.str();
    bytes->assign(text.begin(), text.end());
  } catch (const std::exception& e) {
    return Status::Error(ROAM_ERROR_INTERNAL, std::string("glTF export: ") + e.what());
  }
  return Status::Ok();
}

Status ExportGltfAnimation(const Clip& clip, const GltfExportOptions& options, const std::string& path) {
  const bool binary = io::LowercaseExtension(path) == ".glb";
  if (!binary && io::LowercaseExtension(path) != ".gltf") {
    return Status::Error(ROAM_ERROR_UNSUPPORTED, path + ": expected a .gltf or .glb file name");
  }
  std::vector<uint8_t> bytes;
  ROAM_RETURN_IF_ERROR(EncodeGltfAnimation(clip, options, binary, &bytes));
  return io::WriteWholeFile(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace roam
