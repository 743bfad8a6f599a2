#include "gps/spd_energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "gps/body_capsules.h"
#include "math/rotation.h"
#include "skeleton/forward_kinematics.h"

namespace roam::gps {
namespace {

constexpr float kSupportMargin = 0.04f;  // E_s: how far inside the seat's outline the hips stay
constexpr float kSupportLift = 0.08f;    // E_s: and how far above its height at least
constexpr float kFacingCos = 0.94f;      // E_o: within 20° of the seat's front costs nothing

bool Finite(const SpdPose& pose) {
  if (!pose.root_translation.allFinite()) return false;
  for (const math::Vec3& r : pose.rotations) {
    if (!r.allFinite()) return false;
  }
  return true;
}

// E_c: the body as capsules (gps/body_capsules.h), sampled at every joint and every bone's
// midpoint (radii × scale); each obstacle point closer than a sample's radius adds (r − d)².
// Gradients go into position_gradients.
float BodyClearancePenalty(std::span<const math::Vec3> positions, std::span<const math::Vec3> obstacle, float scale, float weight,
                           std::span<math::Vec3> position_gradients) {
  const Skeleton& skeleton = CanonicalSkeleton();
  float penalty = 0.0f;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    if (kCanonicalBodyRadius[j] == 0.0f) continue;
    const int parent = skeleton.parents[j];
    for (int sample = 0; sample < (parent >= 0 ? 2 : 1); ++sample) {
      const math::Vec3 c = sample == 0 ? positions[j] : math::Vec3(0.5f * (positions[j] + positions[parent]));
      const float radius = scale * (sample == 0 ? kCanonicalBodyRadius[j] : 0.5f * (kCanonicalBodyRadius[j] + kCanonicalBodyRadius[parent]));
      const float r2 = radius * radius;
      math::Vec3 g = math::Vec3::Zero();
      for (const math::Vec3& x : obstacle) {
        const math::Vec3 d = c - x;
        const float d2 = d.squaredNorm();
        if (d2 >= r2 || d2 == 0.0f) continue;
        const float dist = std::sqrt(d2);
        penalty += (radius - dist) * (radius - dist);
        g -= (2.0f * (radius - dist) / dist) * d;
      }
      g *= weight;
      if (sample == 0) {
        position_gradients[j] += g;
      } else {
        position_gradients[j] += 0.5f * g;
        position_gradients[parent] += 0.5f * g;
      }
    }
  }
  return weight * penalty;
}

}  // namespace

void SpdPoseForwardKinematics(const SpdPose& pose, std::span<math::Quat> local, std::span<math::Quat> world,
                              std::span<math::Vec3> positions) {
  for (int j = 0; j < kCanonicalJointCount; ++j) local[j] = math::QuatFromRotationVector(pose.rotations[j]);
  ForwardKinematicsJob fk{&CanonicalSkeleton(), pose.root_translation, local, {}, world, positions};
  fk.Run();  // sizes are fixed by the arrays: cannot fail
}

std::array<math::Vec3, kCanonicalJointCount> SpdPoseJointPositions(const SpdPose& pose) {
  std::array<math::Quat, kCanonicalJointCount> local, world;
  std::array<math::Vec3, kCanonicalJointCount> positions;
  SpdPoseForwardKinematics(pose, local, world, positions);
  return positions;
}

Clip SpdPoseClip(const SpdPose& pose) {
  Clip clip;
  clip.skeleton = CanonicalSkeleton();
  clip.AddFrame();
  clip.root_translations[0] = pose.root_translation;
  for (int j = 0; j < kCanonicalJointCount; ++j) clip.Rotation(0, j) = math::QuatFromRotationVector(pose.rotations[j]);
  return clip;
}

math::Vec3 PelvisForward(std::span<const math::Vec3> p) {
  math::Vec3 f = (p[kLeftUpLeg] - p[kRightUpLeg]).cross(math::Vec3::UnitY());
  f.y() = 0.0f;
  return f.norm() > 0 ? math::Vec3(f.normalized()) : math::Vec3::UnitZ();
}

float TorsoUp(std::span<const math::Vec3> p) { return (p[kNeck] - p[kHips]).normalized().y(); }

int SoleJoint(std::span<const math::Vec3> p, int side) {
  const int ankle = side == 0 ? kLeftFoot : kRightFoot;
  const int toe = side == 0 ? kLeftToeBase : kRightToeBase;
  return p[toe].y() < p[ankle].y() - kCanonicalAnkleHeight ? toe : ankle;
}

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
  SpdPoseForwardKinematics(pose, local, world, positions);
  std::vector<math::Vec3> points(queries.size());
  SpdQueryPositions(queries, world, positions, points);
  ndf::NdfQueryWorkspace workspace;
  ROAM_RETURN_IF_ERROR(workspace.Prepare(model.config, static_cast<int>(points.size())));
  descriptors->assign(points.size() * static_cast<size_t>(model.config.DescriptorDim()), 0.0f);
  ndf::NdfEvaluateJob job{&model, &object, points, &workspace, {}, *descriptors};
  return job.Run();
}

Status SpdEnergy::Prepare(const ndf::NdfModel* model, const ndf::ObjectLatent* target, std::span<const SpdQuery> queries,
                          std::span<const float> reference, const SpdPriors* priors, std::span<const math::Vec3> obstacle,
                          const SeatRegion* seat) {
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
  priors_ = priors;
  obstacle_ = obstacle;
  seat_ = seat;
  near_obstacle_.assign(obstacle.size(), math::Vec3::Zero());
  footprint_centre_.setZero();
  footprint_radius_ = 0.0f;
  if (!obstacle.empty()) {
    for (const math::Vec3& p : obstacle) footprint_centre_ += p;
    footprint_centre_ /= static_cast<float>(obstacle.size());
    footprint_centre_.y() = 0.0f;
    for (const math::Vec3& p : obstacle) footprint_radius_ = std::max(footprint_radius_, std::hypot(p.x() - footprint_centre_.x(), p.z() - footprint_centre_.z()));
  }
  query_positions_.assign(queries.size(), math::Vec3::Zero());
  query_gradients_.assign(queries.size(), math::Vec3::Zero());
  query_weights_.assign(queries.size(), 1.0f);
  return Status::Ok();
}

Status SpdEnergy::Evaluate(const SpdPose& pose, const SpdWeights& weights, SpdTerms* terms, SpdPose* gradient) {
  if (model_ == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate before Prepare");
  if (terms == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: terms is null");
  if (!Finite(pose)) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: the pose is not finite");
  if ((weights.angle_limits > 0.0f || weights.pose_prior > 0.0f || weights.foot_contact > 0.0f) && priors_ == nullptr) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: E_a / E_r / E_k switched on without priors");
  }
  SpdPoseForwardKinematics(pose, local_, world_, positions_);
  SpdQueryPositions(queries_, world_, positions_, query_positions_);
  // A weighted mean over queries, so the λ of the other terms do not depend on the query count.
  float weight_sum = 0.0f;
  for (size_t i = 0; i < queries_.size(); ++i) weight_sum += weights.group[queries_[i].group];
  if (!(weight_sum > 0.0f)) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "SpdEnergy::Evaluate: the group weights sum to zero");
  for (size_t i = 0; i < queries_.size(); ++i) query_weights_[i] = weights.group[queries_[i].group] / weight_sum;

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
  terms->foot = 0.0f;
  if (weights.foot_contact > 0.0f && priors_ != nullptr) {
    for (int side = 0; side < 2; ++side) {
      if (priors_->planted_sole_height[side] < 0.0f) continue;
      const int joint = SoleJoint(positions_, side);
      const float sole = positions_[joint].y() - (joint == kLeftFoot || joint == kRightFoot ? kCanonicalAnkleHeight : 0.0f);
      const float off = sole - weights.floor_height - priors_->planted_sole_height[side];
      terms->foot += weights.foot_contact * off * off;
      position_gradients_[joint].y() += 2.0f * weights.foot_contact * off;
    }
  }
  // λ_t max(0, ‖hips − centre‖_xz − radius)².
  terms->footprint = 0.0f;
  if (weights.footprint > 0.0f && !obstacle_.empty()) {
    math::Vec3 d = positions_[kHips] - footprint_centre_;
    d.y() = 0.0f;
    const float out = d.norm() - footprint_radius_;
    if (out > 0.0f) {
      terms->footprint = weights.footprint * out * out;
      position_gradients_[kHips] += (2.0f * weights.footprint * out / d.norm()) * d;
    }
  }
  // λ_s (max(0, m − depth(hips))² + max(0, seat + 3 cm − hips_y)²): the hips at least m
  // inside the sitting surface's outline seen from above (m = 4 cm, or half the surface's
  // depth on a small stool top), and above it, not under a stool's thin top.
  terms->support = 0.0f;
  if (weights.support > 0.0f && seat_ != nullptr && !seat_->empty()) {
    const float margin = std::min(kSupportMargin, 0.5f * seat_->deepest);
    math::Vec3 towards;
    const float excess = margin - seat_->Depth(positions_[kHips], &towards);
    if (excess > 0.0f) {
      terms->support += weights.support * excess * excess;
      position_gradients_[kHips] -= (2.0f * weights.support * excess) * towards;
    }
    const float under = seat_->snap.y() + kSupportLift - positions_[kHips].y();
    if (under > 0.0f) {
      terms->support += weights.support * under * under;
      position_gradients_[kHips].y() -= 2.0f * weights.support * under;
    }
  }
  // λ_o max(0, c − f·front)², f = the pelvis forward (left hip − right hip) × up, horizontal
  // and normalised, c = cos 20°: a sitter faces away from the backrest.
  terms->facing = 0.0f;
  if (weights.facing > 0.0f && seat_ != nullptr && seat_->has_front && priors_ != nullptr && priors_->faces_front) {
    const math::Vec3 d = positions_[kLeftUpLeg] - positions_[kRightUpLeg];
    const float n = std::hypot(d.x(), d.z());
    if (n > 1e-6f) {
      const math::Vec3& front = seat_->front;
      const float along = (-d.z() * front.x() + d.x() * front.z()) / n;
      const float short_by = kFacingCos - along;
      if (short_by > 0.0f) {
        terms->facing = weights.facing * short_by * short_by;
        const float scale = -2.0f * weights.facing * short_by;
        const math::Vec3 d_along(front.z() / n - along * d.x() / (n * n), 0.0f, -front.x() / n - along * d.z() / (n * n));
        position_gradients_[kLeftUpLeg] += scale * d_along;
        position_gradients_[kRightUpLeg] -= scale * d_along;
      }
    }
  }
  // λ_u max(0, c_min − c)², c = the vertical part of the hips→neck direction: the root stage
  // may not lower planted feet by pitching the whole body forward (bar-height stools).
  terms->upright = 0.0f;
  if (weights.upright > 0.0f && priors_ != nullptr && priors_->torso_up_min > -1.0f) {
    const math::Vec3 v = positions_[kNeck] - positions_[kHips];
    const float n = v.norm();
    const float c = v.y() / std::max(n, 1e-6f);
    const float short_by = priors_->torso_up_min - c;
    if (short_by > 0.0f && n > 1e-6f) {
      terms->upright = weights.upright * short_by * short_by;
      const math::Vec3 dc = (math::Vec3::UnitY() - c * v / n) / n;
      const math::Vec3 g = -2.0f * weights.upright * short_by * dc;
      position_gradients_[kNeck] += g;
      position_gradients_[kHips] -= g;
    }
  }
  terms->clearance = 0.0f;
  if (weights.clearance > 0.0f && !obstacle_.empty()) {
    // Only points inside the body's padded bounding box can touch a capsule: one pass over the
    // cloud, then the capsule samples against the few points near the body.
    math::Vec3 lo = positions_[0], hi = positions_[0];
    for (const math::Vec3& p : positions_) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const float pad = 0.1f * weights.body_scale;  // the largest radius
    size_t near = 0;
    for (const math::Vec3& p : obstacle_) {
      if ((p.array() >= lo.array() - pad).all() && (p.array() <= hi.array() + pad).all()) near_obstacle_[near++] = p;
    }
    terms->clearance = BodyClearancePenalty(positions_, std::span<const math::Vec3>(near_obstacle_).first(near), weights.body_scale,
                                            weights.clearance, position_gradients_);
  }

  // λ_r Σ_j ‖c_j − c_ref,j‖² on the root-less pose (its gradient has no root part).
  terms->prior = 0.0f;
  canonical_tangent_.fill(math::Vec3::Zero());
  if (weights.pose_prior > 0.0f) {
    canonical_local_[0] = math::Quat::Identity();
    for (int j = 1; j < kCanonicalJointCount; ++j) canonical_local_[j] = local_[j];
    ForwardKinematicsJob fk{&CanonicalSkeleton(), math::Vec3::Zero(), canonical_local_, {}, canonical_world_, canonical_positions_};
    fk.Run();
    for (int j = 0; j < kCanonicalJointCount; ++j) {
      const math::Vec3 d = canonical_positions_[j] - priors_->canonical_reference[j];
      terms->prior += weights.pose_prior * d.squaredNorm();
      canonical_gradients_[j] = 2.0f * weights.pose_prior * d;
    }
    if (gradient != nullptr) {
      math::Vec3 unused;
      PoseGradientJob back{&CanonicalSkeleton(), canonical_world_, canonical_positions_, canonical_gradients_, canonical_tangent_, &unused, scratch_, {}};
      back.Run();
      canonical_tangent_[0].setZero();
    }
  }

  // λ_a E_a, straight on the rotation vectors.
  terms->angle = 0.0f;
  if (gradient != nullptr) gradient->rotations.fill(math::Vec3::Zero());
  if (weights.angle_limits > 0.0f) {
    std::array<math::Vec3, kCanonicalJointCount>& angle_gradient = scratch_limits_;
    angle_gradient.fill(math::Vec3::Zero());
    terms->angle = weights.angle_limits * JointLimitPenalty(priors_->limits, pose.rotations, angle_gradient);
    if (gradient != nullptr) {
      for (int j = 0; j < kCanonicalJointCount; ++j) gradient->rotations[j] = weights.angle_limits * angle_gradient[j];
    }
  }
  if (gradient == nullptr) return Status::Ok();

  FoldSpdQueryGradients(queries_, query_positions_, positions_, query_gradients_, position_gradients_, moments_);
  PoseGradientJob back{&CanonicalSkeleton(), world_, positions_, position_gradients_, tangent_, &gradient->root_translation, scratch_, moments_};
  back.Run();  // sizes are fixed by the arrays: cannot fail
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    // The root-less pose shares every local rotation but the root's, so tangents add.
    gradient->rotations[j] += RotationVectorGradient(pose.rotations[j], tangent_[j] + canonical_tangent_[j]);
  }
  return Status::Ok();
}

}  // namespace roam::gps
