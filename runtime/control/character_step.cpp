#include "control/character_step.h"

#include <algorithm>
#include <cmath>

#include "control/bidirectional_blend.h"
#include "control/foot_contact_ik.h"
#include "control/pose_fit.h"
#include "control/trajectory.h"
#include "math/rotation.h"

namespace roam::control {
namespace {

using lnsm::kJoints;

// The network's future keys in the goal frame (kOutInverseTrajectory), in world space.
FutureKeys InverseFuture(const lnsm::RootFrame& goal_root, std::span<const float> output, const FutureKeys& ego) {
  FutureKeys keys = ego;
  for (int k = 0; k < lnsm::kFutureKeys; ++k) {
    const float* q = output.data() + lnsm::kOutInverseTrajectory + 4 * k;
    keys[k].position = goal_root.ToWorld(Vec3(q[0], 0.0f, q[1]));
    keys[k].position.y() = 0.0f;
    const Vec3 d = goal_root.ToWorldDirection(Vec3(q[2], 0.0f, q[3]));
    if (d.squaredNorm() > 1e-8f) keys[k].direction = d.normalized();
  }
  return keys;
}

constexpr float kStandingSlack = 0.06f;  // m the hips may rise above their rest height
constexpr float kLowestStance = 0.9f;     // of the rest hip height, for an upright body

// Turns (about the root) and moves the pose toward the control; `strength` scales both.
// `hold`: where a character told to stand still stays (null: nowhere in particular).
void Steer(const StepSettings& settings, const Control& control, const Vec3* hold, float strength, std::span<Vec3> positions,
           std::span<Quat> rotations) {
  if (strength <= 0.0f) return;
  const lnsm::RootFrame root = lnsm::RootFrameFromPose(positions);
  const Vec3 facing = FlatUnit(control.facing, root.Facing());
  const float max_yaw = settings.steer_max_yaw_rate / lnsm::kFrameRate;
  const float dyaw = strength * std::clamp(settings.steer_yaw_gain * math::WrapAngle(std::atan2(facing.x(), facing.z()) - root.yaw), -max_yaw, max_yaw);
  Vec3 move = Vec3::Zero();
  if (control.has_target || hold != nullptr) {
    const Vec3 target = control.has_target ? control.target : *hold;
    const Vec3 to(target.x() - root.position.x(), 0.0f, target.z() - root.position.z());
    if (to.norm() < settings.steer_radius) {
      move = strength * settings.steer_position_gain * to;
      const float cap = settings.steer_max_speed / lnsm::kFrameRate;
      if (move.norm() > cap) move *= cap / move.norm();
    }
  }
  const Quat turn(Eigen::AngleAxisf(dyaw, Vec3::UnitY()));
  for (size_t j = 0; j < positions.size(); ++j) {
    positions[j] = root.position + turn * (positions[j] - root.position) + move;
    rotations[j] = (turn * rotations[j]).normalized();
  }
}

// Grounding and stance for an upright body with no goal (sitting and lying lift the body
// onto furniture, so neither acts while a goal is set):
//  - no body stands taller than straight legs allow: far outside its data (fast random
//    control) the network can drift the whole body upward, so the hips are capped;
//  - the shipped network's idle sinks in closed loop (hips 0.96 -> 0.38 m over 30 s standing
//    still, knees slowly bending), so the hips are held at least kLowestStance of their rest
//    height. The contact IK after this keeps planted feet on the floor.
void KeepStance(bool goal_active, const lnsm::ActionValues& actions, std::span<Vec3> positions) {
  if (goal_active) return;
  const float rest_hips = CanonicalSkeleton().rest_offsets[kHips].y();
  float shift = 0.0f;
  if (positions[kHips].y() > rest_hips + kStandingSlack) shift = rest_hips + kStandingSlack - positions[kHips].y();
  const float upright = std::clamp(1.0f - actions[lnsm::kSit] - actions[lnsm::kLie], 0.0f, 1.0f);
  if (positions[kHips].y() < kLowestStance * rest_hips) shift = upright * (kLowestStance * rest_hips - positions[kHips].y());
  if (shift != 0.0f)
    for (Vec3& p : positions) p.y() += shift;
}

bool Finite(const std::array<Vec3, kJoints>& p) {
  for (const Vec3& v : p)
    if (!v.allFinite()) return false;
  return true;
}

// Everything after the network for one character.
bool Advance(const lnsm::DecodedOutput& out, std::span<const float> output, const StepSettings& settings,
             CharacterState* s) {
  const lnsm::GoalView goal = s->goal.View();
  float w = 0.0f;
  if (goal.Active()) {
    s->goal_distance = MeanJointDistance(s->positions, s->goal.positions);
    w = settings.bidirectional_blending ? BidirectionalWeight(s->actions[s->goal.action], s->goal_distance) : 0.0f;
  }
  s->blend_weight = w;
  std::array<Vec3, kJoints> target;
  std::array<Quat, kJoints> axes;
  for (int j = 0; j < kJoints; ++j) {
    target[j] = out.positions[j] + w * (out.inverse_positions[j] - out.positions[j]);
    axes[j] = RotationFromAxes(out.forwards[j], out.ups[j], s->rotations[j]);
    if (w > 0.0f) axes[j] = axes[j].slerp(w, math::SameHemisphere(s->goal.rotations[j], axes[j]));
  }
  if (!Finite(target)) return false;
  const std::array<Vec3, kJoints> previous = s->positions;
  PoseFitJob fit{target, axes, s->rotations, s->positions};
  if (!fit.Run()) return false;
  // Standing still means staying put: the idle also wanders (2 m in 30 s), so a character
  // with no speed and no target is held where it stopped.
  const bool still = !s->control.has_target && !WantsToMove(s->control, s->root);
  if (still && !s->holding) s->hold = s->root.position;
  s->holding = still;
  Steer(settings, s->control, still ? &s->hold : nullptr, 1.0f - w, s->positions, s->rotations);
  KeepStance(goal.Active(), s->actions, s->positions);
  if (settings.foot_ik) {
    FootContactIkJob ik;
    ik.contacts = out.contacts;
    ik.previous_positions = previous;
    ik.influence = 1.0f - w;
    ik.locks = s->feet;
    ik.world_rotations = s->rotations;
    ik.world_positions = s->positions;
    if (!ik.Run()) return false;
  }
  for (int j = 0; j < kJoints; ++j) s->velocities[j] = (s->positions[j] - previous[j]) * lnsm::kFrameRate;
  s->contacts[0] = std::clamp(out.contacts[0], 0.0f, 1.0f);
  s->contacts[1] = std::clamp(out.contacts[1], 0.0f, 1.0f);
  s->root = lnsm::RootFrameFromPose(s->positions);

  FutureKeys predicted;
  std::copy(out.future_keys.begin(), out.future_keys.end(), predicted.begin());
  if (w > 0.0f) {
    const FutureKeys inverse = InverseFuture(lnsm::RootFrameFromPose(s->goal.positions), output, predicted);
    for (int k = 0; k < lnsm::kFutureKeys; ++k) predicted[k] = LerpKey(predicted[k], inverse[k], w);
  }
  s->future = BlendFuture(predicted, DesiredFuture(s->root, s->control, s->goal));
  // The current key walks toward the first future key (5 frames ahead) by a fifth a frame.
  float sum = 0.0f;
  for (int a = 0; a < lnsm::kActionCount; ++a) {
    s->actions[a] = std::max(0.0f, s->actions[a] + (s->future[0].actions[a] - s->actions[a]) / lnsm::kKeyStepFrames);
    sum += s->actions[a];
  }
  if (sum > 0.0f)
    for (float& a : s->actions) a /= sum;
  lnsm::TrajectoryKey now;
  now.position = s->root.position;
  now.direction = s->root.Facing();
  now.actions = s->actions;
  PushHistory(now, s);
  s->phase = std::fmod(s->phase + std::clamp(out.phase_delta, 0.0f, 0.25f), 1.0f);
  ++s->frame;
  return true;
}

}  // namespace

Status CharacterStepBuffers::Allocate(const lnsm::LnsmModel& model, int max_characters) {
  if (max_characters < 1) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "CharacterStepBuffers: capacity < 1");
  ROAM_RETURN_IF_ERROR(workspace_.Allocate(model, max_characters));
  frame_.resize(max_characters, lnsm::kFrameInputSize);
  goal_.resize(max_characters, lnsm::kGoalInputSize);
  gating_.resize(max_characters, lnsm::kGatingInputSize);
  output_.resize(max_characters, lnsm::kOutputSize);
  return Status::Ok();
}

bool CharacterStepJob::Run() const {
  if (model == nullptr || buffers == nullptr || characters.empty() ||
      static_cast<int>(characters.size()) > buffers->Capacity())
    return false;
  const int n = static_cast<int>(characters.size());
  auto row = [](lnsm::RowMatrixXf& m, int i) { return std::span<float>(m.row(i).data(), static_cast<size_t>(m.cols())); };
  for (int i = 0; i < n; ++i) {
    const CharacterState& s = *characters[i];
    const Keys keys = AssembleKeys(s);
    const lnsm::PoseView pose{s.positions, s.rotations, s.velocities};
    if (!lnsm::WriteFrameInput(s.root, pose, keys, row(buffers->frame_, i)) ||
        !lnsm::WriteGoalInput(s.root, keys, s.goal.View(), row(buffers->goal_, i)) ||
        !lnsm::WriteGatingInput(s.phase, keys, row(buffers->gating_, i)))
      return false;
  }
  lnsm::LnsmStepJob step;
  step.model = model;
  step.workspace = &buffers->workspace_;
  step.count = n;
  const auto rows = [n](lnsm::RowMatrixXf& m) { return std::span<float>(m.data(), static_cast<size_t>(n * m.cols())); };
  step.frame_inputs = rows(buffers->frame_);
  step.goal_inputs = rows(buffers->goal_);
  step.gating_inputs = rows(buffers->gating_);
  step.outputs = rows(buffers->output_);
  if (!step.Run()) return false;
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    CharacterState* s = characters[i];
    lnsm::DecodedOutput out;
    if (!lnsm::DecodeOutput(s->root, s->goal.View(), row(buffers->frame_, i), row(buffers->output_, i), &out) ||
        !Advance(out, row(buffers->output_, i), settings, s))
      ok = false;
  }
  return ok;
}

void FootSkate(const CharacterState& s, std::span<const Vec3> previous, float out[2]) {
  for (int side = 0; side < 2; ++side) {
    const int ankle = side == 0 ? kLeftFoot : kRightFoot;
    const Vec3 d = s.positions[ankle] - previous[ankle];
    out[side] = s.contacts[side] > 0.5f ? Vec3(d.x(), 0.0f, d.z()).norm() * lnsm::kFrameRate : 0.0f;
  }
}

}  // namespace roam::control
