#include "gps/goal_references.h"

#include <array>
#include <cmath>

#include "bundle/bundle_io.h"
#include "ndf/ndf_bundle.h"

namespace roam::gps {
namespace {

std::string Key(int index, const char* field) { return "ref" + std::to_string(index) + "." + field; }

Status Parse(const bundle::ModelData& data, std::string what) {
  return Status::Error(ROAM_ERROR_PARSE, "goal references '" + data.name + "': " + what);
}

std::vector<float> Flatten(std::span<const math::Vec3> v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const math::Vec3& p : v) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

void Unflatten(const std::vector<float>& data, std::span<math::Vec3> out) {
  for (size_t i = 0; i < out.size(); ++i) out[i] = math::Vec3(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
}

}  // namespace

const char* GoalActionName(GoalAction action) { return action == GoalAction::kLie ? "lie" : "sit"; }

Status LoadGoalReferences(const bundle::ModelData& data, GoalReferenceSet* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "LoadGoalReferences: out is null");
  if (data.kind != kGoalReferencesKind) {
    return Status::Error(ROAM_ERROR_UNSUPPORTED, "model '" + data.name + "' is of kind '" + data.kind + "', not goal_references");
  }
  GoalReferenceSet set;
  const std::array<int32_t, 2> limit_shape{kCanonicalJointCount, 3};
  const bundle::TensorData* lower = nullptr;
  const bundle::TensorData* upper = nullptr;
  ROAM_RETURN_IF_ERROR(data.GetTensor("limits.lower", limit_shape, &lower));
  ROAM_RETURN_IF_ERROR(data.GetTensor("limits.upper", limit_shape, &upper));
  Unflatten(lower->data, set.limits.lower);
  Unflatten(upper->data, set.limits.upper);
  int count = 0;
  ROAM_RETURN_IF_ERROR(data.config.GetInt("reference_count", &count));
  if (count < 1 || count > 64) return Parse(data, "reference_count must be 1..64");
  for (int i = 0; i < count; ++i) {
    GoalReference ref;
    std::string action;
    ROAM_RETURN_IF_ERROR(data.config.GetString(Key(i, "name"), &ref.name));
    ROAM_RETURN_IF_ERROR(data.config.GetString(Key(i, "action"), &action));
    ROAM_RETURN_IF_ERROR(data.config.GetString(Key(i, "category"), &ref.category));
    if (action != "sit" && action != "lie") return Parse(data, Key(i, "action") + " is '" + action + "', expected sit or lie");
    ref.action = action == "lie" ? GoalAction::kLie : GoalAction::kSit;
    const bundle::TensorData* root = nullptr;
    const bundle::TensorData* rotations = nullptr;
    ROAM_RETURN_IF_ERROR(data.GetTensor(Key(i, "root_translation"), std::array<int32_t, 1>{3}, &root));
    ROAM_RETURN_IF_ERROR(data.GetTensor(Key(i, "rotations"), limit_shape, &rotations));
    ref.pose.root_translation = math::Vec3(root->data[0], root->data[1], root->data[2]);
    Unflatten(rotations->data, ref.pose.rotations);
    const bundle::TensorData* cloud = data.FindTensor(Key(i, "cloud"));
    if (cloud == nullptr || cloud->shape.size() != 2 || cloud->shape[1] != 3 || cloud->shape[0] < 64 ||
        cloud->shape[0] > kMaxReferenceCloudPoints) {
      return Parse(data, Key(i, "cloud") + " must be an [N, 3] tensor with 64 <= N <= 10^6");
    }
    ref.cloud.resize(cloud->shape[0]);
    Unflatten(cloud->data, ref.cloud);
    set.references.push_back(std::move(ref));
  }
  *out = std::move(set);  // bundle floats are verified finite by the reader
  return Status::Ok();
}

Status ReadGoalBundle(const std::string& path, ndf::NdfModel* model, GoalReferenceSet* references) {
  bundle::ModelBundle file;
  ROAM_RETURN_IF_ERROR(bundle::ReadBundleFile(path, &file));
  const bundle::ModelData* ndf_data = nullptr;
  const bundle::ModelData* refs_data = nullptr;
  ROAM_RETURN_IF_ERROR(file.GetModelByKind("ndf", &ndf_data));
  ROAM_RETURN_IF_ERROR(file.GetModelByKind(kGoalReferencesKind, &refs_data));
  ROAM_RETURN_IF_ERROR(ndf::LoadNdfModel(*ndf_data, model));
  return LoadGoalReferences(*refs_data, references);
}

bundle::ModelData GoalReferencesToModel(const GoalReferenceSet& set, std::string model_name) {
  bundle::ModelData m;
  m.name = std::move(model_name);
  m.kind = std::string(kGoalReferencesKind);
  m.AddTensor("limits.lower", {kCanonicalJointCount, 3}, Flatten(set.limits.lower));
  m.AddTensor("limits.upper", {kCanonicalJointCount, 3}, Flatten(set.limits.upper));
  m.config.SetInt("reference_count", static_cast<int64_t>(set.references.size()));
  for (size_t i = 0; i < set.references.size(); ++i) {
    const GoalReference& ref = set.references[i];
    const int k = static_cast<int>(i);
    m.config.SetString(Key(k, "name"), ref.name);
    m.config.SetString(Key(k, "action"), GoalActionName(ref.action));
    m.config.SetString(Key(k, "category"), ref.category);
    const math::Vec3& t = ref.pose.root_translation;
    m.AddTensor(Key(k, "root_translation"), {3}, {t.x(), t.y(), t.z()});
    m.AddTensor(Key(k, "rotations"), {kCanonicalJointCount, 3}, Flatten(ref.pose.rotations));
    m.AddTensor(Key(k, "cloud"), {static_cast<int32_t>(ref.cloud.size()), 3}, Flatten(ref.cloud));
  }
  return m;
}

}  // namespace roam::gps
