// One autoregressive l-NSM frame for a batch of characters (docs/animation.md): trajectory
// keys from history and control, the network's inputs, one batched network step, then per
// character: decode, bidirectional blending toward the goal, skeleton fit, foot-contact IK,
// and the state carried to the next frame. A job in the ozz style: buffers are sized once
// (CharacterStepBuffers::Allocate) and Run() never allocates.
#pragma once
#include <span>

#include "control/character_state.h"
#include "lnsm/lnsm_network.h"

namespace roam::control {

struct StepSettings {
  bool bidirectional_blending = true;  // off: the ego prediction alone (the paper's ablation)
  bool foot_ik = true;
  // Root steering (beyond the paper, docs/animation.md §3): the network follows the
  // trajectory only loosely (it turns on the spot at ~30°/s), so the whole pose is turned
  // toward the control's facing and, within a metre of a control target, moved toward it,
  // by a bounded amount each frame. Feet stay put through the contact IK.
  float steer_yaw_gain = 0.1f;                       // of the facing error per frame
  float steer_max_yaw_rate = 120.0f * math::kDegToRad;  // rad/s
  float steer_position_gain = 0.08f;                 // of the target error per frame
  float steer_max_speed = 0.45f;                     // m/s
  float steer_radius = 1.0f;                         // m: position steering near a target only
};

class CharacterStepBuffers {
 public:
  Status Allocate(const lnsm::LnsmModel& model, int max_characters);
  int Capacity() const { return workspace_.Capacity(); }

 private:
  friend struct CharacterStepJob;
  lnsm::LnsmWorkspace workspace_;
  lnsm::RowMatrixXf frame_, goal_, gating_, output_;
};

struct CharacterStepJob {
  const lnsm::LnsmModel* model = nullptr;
  CharacterStepBuffers* buffers = nullptr;   // Capacity() >= characters.size()
  std::span<CharacterState* const> characters;
  StepSettings settings;
  bool Run() const;
};

// Horizontal speed (m/s) of each ankle over the last frame while the network said it was in
// contact, else 0: the foot-skating measure (docs/animation.md §4).
void FootSkate(const CharacterState& state, std::span<const Vec3> previous_positions, float out[2]);

}  // namespace roam::control
