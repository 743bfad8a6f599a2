#include "gps/spd_energy.h"

#include <cmath>
#include <string>

#include "math/rotation.h"
#include "skeleton/forward_kinematics.h"

namespace roam::gps {
namespace {

bool Finite(const SpdPose& pose) {
  if (!pose.root_translation.allFinite()) return false;
  for (const math::Vec3& r : pose.rotations) {
    if (!r.allFinite()) return false;
  }
  return true;
}

// FK of an SpdPose into caller-owned arrays.
void PoseForwardKinematics(const SpdPose& pose, std::span<math::Quat> local, std::span<math::Quat> world, std::span<math::Vec3> positions) {
  for (int j = 0; j < kCanonicalJointCount; ++j) local[j] = math::QuatFromRotationVector(pose.rotations[j]);
  ForwardKinematicsJob fk{&CanonicalSkeleton(), pose.root_translation, local, {}, world, positions};
  fk.Run();  // sizes are fixed by the arrays: cannot fail
}

}  // namespace

SpdPose SpdPose::FromLocal(const math::Vec3& root_translation, std::span<const math::Quat> local_rotations) {
  SpdPose pose;
  pose.root_translation = root_translation;
  for (int j = 0; j < kCanonicalJointCount && j < static_cast<int>(local_rotations.size()); ++j) {
    pose.rotations[j] = math::RotationVectorFromQuat(local_rotations[j]);
  }
  return pose;
}

Status ComputeSpdDescriptors(const ndf::NdfModel& model, const ndf::ObjectLatent& object, std::span<const SpdQuery> queries,
                             const SpdPose& pose, std::vector<float>* descriptors) {
  if (descriptors == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeSpdDescriptors: descriptors is null");
  if (queries.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeSpdDescriptors: no queries");
  if (!Finite(pose)) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ComputeSpdDescriptors: the pose is not finite");
  std::array<math::Quat, kCanonicalJointCount> local, world;
  std::array<math::Vec3, kCanonicalJointCount> positions;
  PoseForwardKinematics(pose, local, world, positions);
  std::vector<math::Vec3> points(queries.size());
  SpdQueryPositions(queries, world, positions, points);
  ndf::NdfQueryWorkspace workspace;
  ROAM_RETURN_IF_ERROR(workspace.Prepare(model.config, static_cast<int>(points.size())));
  descriptors->assign(points.size() * static_cast<size_t>(model.config.DescriptorDim()), 0.0f);
  ndf::NdfEvaluateJob job{&model, &object, points, &workspace, {}, *descriptors};
  return job.Run();
}

Status SpdEnergy::Prepare(const ndf::NdfModel* model, const ndf::ObjectLatent* target, std::span<const SpdQuery> queries,
                          std::span<const float> reference) {
  if (model == nullptr || target == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy: model or target is null");
  if (queries.empty()) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy: no queries");
  if (reference.size() != queries.size() * static_cast<size_t>(model->config.DescriptorDim())) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy: the reference holds " + std::to_string(reference.size()) +
                                                          " floats, expected D per query");
  }
  for (const SpdQuery& q : queries) {
    if (q.joint < 0 || q.joint >= kCanonicalJointCount || q.group < 0 || q.group >= kSpdGroupCount) {
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy: a query names a joint or group out of range");
    }
  }
  ROAM_RETURN_IF_ERROR(workspace_.Prepare(model->config, static_cast<int>(queries.size())));
  model_ = model;
  target_ = target;
  queries_ = queries;
  reference_ = reference;
  query_positions_.assign(queries.size(), math::Vec3::Zero());
  query_gradients_.assign(queries.size(), math::Vec3::Zero());
  query_weights_.assign(queries.size(), 1.0f);
  return Status::Ok();
}

Status SpdEnergy::Evaluate(const SpdPose& pose, const SpdWeights& weights, SpdTerms* terms, SpdPose* gradient) {
  if (model_ == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate before Prepare");
  if (terms == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: terms is null");
  if (!Finite(pose)) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: the pose is not finite");
  PoseForwardKinematics(pose, local_, world_, positions_);
  SpdQueryPositions(queries_, world_, positions_, query_positions_);
  for (size_t i = 0; i < queries_.size(); ++i) query_weights_[i] = weights.group[queries_[i].group];

  // E_d and dE_d/dq (docs/ndf.md §7).
  float descriptor_loss = 0.0f;
  ndf::NdfDescriptorGradientJob job;
  job.model = model_;
  job.latent = target_;
  job.queries = query_positions_;
  job.reference = reference_;
  job.query_weights = query_weights_;
  job.workspace = &workspace_;
  job.loss = &descriptor_loss;
  job.gradient = query_gradients_;
  ROAM_RETURN_IF_ERROR(job.Run());
  terms->descriptor = descriptor_loss;

  // λ_f Σ_j min(y_j − G, 0)²: joints below the floor.
  terms->floor = 0.0f;
  position_gradients_.fill(math::Vec3::Zero());
  moments_.fill(math::Vec3::Zero());
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const float below = std::min(positions_[j].y() - weights.floor_height, 0.0f);
    terms->floor += weights.floor * below * below;
    position_gradients_[j].y() += 2.0f * weights.floor * below;
  }
  if (gradient == nullptr) return Status::Ok();

  FoldSpdQueryGradients(queries_, query_positions_, positions_, query_gradients_, position_gradients_, moments_);
  PoseGradientJob back{&CanonicalSkeleton(), world_, positions_, position_gradients_, tangent_, &gradient->root_translation, scratch_, moments_};
  back.Run();  // sizes are fixed by the arrays: cannot fail
  for (int j = 0; j < kCanonicalJointCount; ++j) gradient->rotations[j] = RotationVectorGradient(pose.rotations[j], tangent_[j]);
  return Status::Ok();
}

}  // namespace roam::gps
