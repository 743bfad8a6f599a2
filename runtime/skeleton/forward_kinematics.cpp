#include "skeleton/forward_kinematics.h"

#include "math/rotation.h"

namespace roam {

bool ForwardKinematicsJob::Validate() const {
  if (skeleton == nullptr) return false;
  const size_t n = static_cast<size_t>(skeleton->JointCount());
  if (n == 0 || local_rotations.size() != n || world_positions.size() != n || world_rotations.size() != n) return false;
  if (!local_translations.empty() && local_translations.size() != n) return false;
  return true;
}

bool ForwardKinematicsJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->JointCount();
  for (int j = 0; j < n; ++j) {
    const int parent = skeleton->parents[j];
    if (parent < 0) {
      world_rotations[j] = local_rotations[j].normalized();
      world_positions[j] = root_translation;
      continue;
    }
    const math::Vec3& offset = local_translations.empty() ? skeleton->rest_offsets[j] : local_translations[j];
    world_positions[j] = world_positions[parent] + world_rotations[parent] * offset;
    world_rotations[j] = (world_rotations[parent] * local_rotations[j]).normalized();
  }
  return true;
}

bool ClipFrameForwardKinematics(const Clip& clip, int frame, std::span<math::Quat> world_rotations,
                                std::span<math::Vec3> world_positions) {
  if (frame < 0 || frame >= clip.FrameCount()) return false;
  const size_t joints = static_cast<size_t>(clip.skeleton.JointCount());
  const size_t first = static_cast<size_t>(frame) * joints;
  if (clip.local_rotations.size() < first + joints) return false;
  ForwardKinematicsJob fk;
  fk.skeleton = &clip.skeleton;
  fk.root_translation = clip.root_translations[frame];
  fk.local_rotations = std::span(clip.local_rotations).subspan(first, joints);
  if (clip.HasLocalTranslations()) {
    if (clip.local_translations.size() < first + joints) return false;
    fk.local_translations = std::span(clip.local_translations).subspan(first, joints);
  }
  fk.world_rotations = world_rotations;
  fk.world_positions = world_positions;
  return fk.Run();
}

bool PoseGradientJob::Validate() const {
  if (skeleton == nullptr || root_translation_gradient == nullptr) return false;
  const size_t n = static_cast<size_t>(skeleton->JointCount());
  return n > 0 && world_rotations.size() == n && world_positions.size() == n && position_gradients.size() == n &&
         rotation_gradients.size() == n && scratch.size() >= 2 * n && (attached_moments.empty() || attached_moments.size() == n);
}

bool PoseGradientJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->JointCount();
  // For joint j: dE/d(delta_j) = R_j^T * sum_{k in subtree(j)} (p_k - p_j) x g_k
  //            = R_j^T * (M_j - p_j x S_j), with S_j = sum g_k and M_j = sum p_k x g_k.
  // An attached point p = p_k + r adds p x g = p_k x g + r x g: its g is already in g_k, its
  // moment r x g arrives in attached_moments[k].
  std::span<math::Vec3> sum_g = scratch.first(n);
  std::span<math::Vec3> sum_pxg = scratch.subspan(n, n);
  for (int k = 0; k < n; ++k) {
    sum_g[k] = position_gradients[k];
    sum_pxg[k] = world_positions[k].cross(position_gradients[k]);
    if (!attached_moments.empty()) sum_pxg[k] += attached_moments[k];
  }
  for (int k = n - 1; k > 0; --k) {  // children come after parents: fold subtrees upward
    const int parent = skeleton->parents[k];
    sum_g[parent] += sum_g[k];
    sum_pxg[parent] += sum_pxg[k];
  }
  for (int j = 0; j < n; ++j) {
    const math::Vec3 world_torque = sum_pxg[j] - world_positions[j].cross(sum_g[j]);
    rotation_gradients[j] = world_rotations[j].conjugate() * world_torque;
  }
  *root_translation_gradient = sum_g[0];
  return true;
}

bool PositionJacobianJob::Validate() const {
  if (skeleton == nullptr) return false;
  const size_t n = static_cast<size_t>(skeleton->JointCount());
  return n > 0 && world_rotations.size() == n && world_positions.size() == n &&
         jacobian.size() == (3 * n) * (3 + 3 * n);
}

bool PositionJacobianJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->JointCount();
  const int rows = 3 * n;
  Eigen::Map<Eigen::MatrixXf> jac(jacobian.data(), rows, 3 + 3 * n);
  jac.setZero();
  for (int k = 0; k < n; ++k) jac.block<3, 3>(3 * k, 0).setIdentity();
  for (int k = 0; k < n; ++k) {
    // Walk from k up to the root: every ancestor j (and k itself) rotates p_k about p_j.
    for (int j = k; j >= 0; j = skeleton->parents[j]) {
      const math::Mat3 axes = world_rotations[j].toRotationMatrix();  // world axes of delta_j
      const math::Vec3 lever = world_positions[k] - world_positions[j];
      for (int a = 0; a < 3; ++a) jac.block<3, 1>(3 * k, 3 + 3 * j + a) = axes.col(a).cross(lever);
    }
  }
  return true;
}

math::Vec3 RotationVectorGradient(const math::Vec3& theta, const math::Vec3& tangent_gradient) {
  return math::RightJacobian(theta).transpose() * tangent_gradient;
}

}  // namespace roam
