#include "control/character_state.h"

#include "skeleton/forward_kinematics.h"

namespace roam::control {

void ResetCharacter(const lnsm::RootFrame& root, CharacterState* state) {
  *state = CharacterState{};
  const Skeleton& skeleton = CanonicalSkeleton();
  std::array<Quat, lnsm::kJoints> local;
  local.fill(Quat::Identity());
  // Arms down by 75 degrees about the forward axis (left arm lies along +X at rest).
  local[kLeftArm] = Quat(Eigen::AngleAxisf(-75.0f * math::kDegToRad, Vec3::UnitZ()));
  local[kRightArm] = Quat(Eigen::AngleAxisf(75.0f * math::kDegToRad, Vec3::UnitZ()));
  local[kHips] = Quat(Eigen::AngleAxisf(root.yaw, Vec3::UnitY()));
  ForwardKinematicsJob fk;
  fk.skeleton = &skeleton;
  fk.root_translation = Vec3(root.position.x(), skeleton.rest_offsets[kHips].y(), root.position.z());
  fk.local_rotations = local;
  fk.world_rotations = state->rotations;
  fk.world_positions = state->positions;
  fk.Run();
  state->root = lnsm::RootFrameFromPose(state->positions);
  for (lnsm::TrajectoryKey& key : state->history) {
    key.position = state->root.position;
    key.direction = state->root.Facing();
    key.actions = state->actions;
  }
  for (lnsm::TrajectoryKey& key : state->future) key = state->history.back();
  for (int side = 0; side < 2; ++side) {
    FootLock& lock = state->feet[side];
    lock.locked = true;
    lock.weight = 1.0f;
    lock.position = state->positions[side == 0 ? kLeftFoot : kRightFoot];
  }
}

}  // namespace roam::control
