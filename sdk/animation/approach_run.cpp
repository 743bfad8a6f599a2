#include "animation/approach_run.h"

#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "math/rotation.h"

namespace roam::sdk {

using math::Vec3;

control::Goal GoalFromPose(const gps::SpdPose& pose, lnsm::Action action) {
  control::Goal goal;
  goal.active = true;
  goal.action = action;
  std::array<math::Quat, kCanonicalJointCount> local;
  gps::SpdPoseForwardKinematics(pose, local, goal.rotations, goal.positions);
  return goal;
}

ApproachStart DrawApproachStart(const control::Goal& goal, const Vec3& front, uint64_t seed) {
  Xoshiro256 rng(seed);
  ApproachStart a;
  a.distance = rng.Uniform(2.0f, 4.0f);
  a.azimuth_deg = rng.Uniform(-90.0f, 90.0f);
  a.facing_off_deg = rng.Uniform(-30.0f, 30.0f);
  const Vec3 hips(goal.positions[kHips].x(), 0.0f, goal.positions[kHips].z());
  a.position = hips + a.distance * (Eigen::AngleAxisf(a.azimuth_deg * math::kDegToRad, Vec3::UnitY()) * front);
  a.yaw = std::atan2(hips.x() - a.position.x(), hips.z() - a.position.z()) + a.facing_off_deg * math::kDegToRad;
  return a;
}

Status RunApproach(const lnsm::LnsmModel& model, const control::Goal& goal, std::span<const Vec3> object_points,
                   const ApproachOptions& options, ApproachResult* out) {
  *out = ApproachResult{};
  control::CharacterState state;
  lnsm::RootFrame root;
  root.position = Vec3(options.start.x(), 0.0f, options.start.z());
  root.yaw = options.start_yaw;
  control::ResetCharacter(root, &state);
  control::CharacterStepBuffers buffers;
  ROAM_RETURN_IF_ERROR(buffers.Allocate(model, 1));
  control::Interaction interaction;
  control::BeginInteraction(goal, object_points, {}, state, &interaction);
  control::CharacterState* batch[1] = {&state};
  control::CharacterStepJob job{&model, &buffers, batch, {}};
  job.settings.bidirectional_blending = options.bidirectional_blending;
  job.settings.foot_ik = options.foot_ik;
  out->hip_pe = out->hand_pe = out->avg_pe = INFINITY;
  for (int f = 0; f < options.frames; ++f) {
    const uint32_t events = control::UpdateInteraction(&interaction, &state);
    if ((events & control::kEventReachedApproach) && out->approach_frame < 0) out->approach_frame = f;
    if ((events & (control::kEventSeated | control::kEventLying)) && out->settled_frame < 0) out->settled_frame = f;
    const auto previous = state.positions;
    if (!job.Run()) return Status::Error(ROAM_ERROR_INTERNAL, "RunApproach: a character step failed");
    float skate[2];
    control::FootSkate(state, previous, skate);
    for (int side = 0; side < 2; ++side)
      if (state.contacts[side] > 0.5f) out->skate_sum += skate[side], ++out->skate_frames;
    float all = 0.0f;
    for (int j = 0; j < kCanonicalJointCount; ++j) {
      out->finite = out->finite && state.positions[j].allFinite();
      all += (state.positions[j] - goal.positions[j]).norm();
    }
    const float hip = (state.positions[kHips] - goal.positions[kHips]).norm();
    const float hands = 0.5f * ((state.positions[kLeftHand] - goal.positions[kLeftHand]).norm() +
                                (state.positions[kRightHand] - goal.positions[kRightHand]).norm());
    out->hip_pe = std::min(out->hip_pe, hip);
    out->hand_pe = std::min(out->hand_pe, hands);
    out->avg_pe = std::min(out->avg_pe, all / static_cast<float>(kCanonicalJointCount));
    out->final_hip_error = hip;
    if (options.record) out->frames.push_back({state.rotations, state.positions, {state.contacts[0], state.contacts[1]}, state.blend_weight});
  }
  return Status::Ok();
}

}  // namespace roam::sdk
