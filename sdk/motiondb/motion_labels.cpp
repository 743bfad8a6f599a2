#include "motiondb/motion_labels.h"

#include <algorithm>
#include <cmath>

#include "skeleton/forward_kinematics.h"

namespace roam::sdk {
namespace {

using math::Quat;
using math::Vec3;

float Smoothstep(float x, float lo, float hi) {
  const float t = std::clamp((x - lo) / (hi - lo), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Height of the lowest point of the sole: the toe joint, or the ankle minus its rest height.
float SoleHeight(const Vec3* p, int ankle, int toe) {
  return std::min(p[toe].y(), p[ankle].y() - kCanonicalAnkleHeight);
}

void LabelContacts(const LabelOptions& o, LabelledClip* c) {
  const int n = c->FrameCount();
  const float fps = c->clip.fps;
  const int ankles[2] = {kLeftFoot, kRightFoot}, toes[2] = {kLeftToeBase, kRightToeBase};
  c->contacts.assign(n, {0.0f, 0.0f});
  for (int f = 0; f < n; ++f) {
    const int g = f > 0 ? f - 1 : std::min(1, n - 1);
    for (int side = 0; side < 2; ++side) {
      const Vec3* p = c->Positions(f);
      const Vec3* q = c->Positions(g);
      Vec3 v = (p[toes[side]] - q[toes[side]]) * fps;
      Vec3 w = (p[ankles[side]] - q[ankles[side]]) * fps;
      v.y() = w.y() = 0.0f;
      const float speed = std::min(v.norm(), w.norm());
      const bool low = SoleHeight(p, ankles[side], toes[side]) < o.contact_height;
      c->contacts[f][side] = low && speed < o.contact_speed ? 1.0f : 0.0f;
    }
  }
}

// Phase: 0 at a left contact onset, 0.5 at a right one, linear in between. Across gaps
// longer than a step (standing, sitting) it runs on at idle_phase_hz, rounded so the next
// onset still lands on its half cycle.
void LabelPhase(const LabelOptions& o, LabelledClip* c) {
  const int n = c->FrameCount();
  const float fps = c->clip.fps;
  struct Onset {
    int frame, side;
  };
  std::vector<Onset> onsets;
  for (int f = 1; f < n; ++f) {
    for (int side = 0; side < 2; ++side) {
      if (c->contacts[f][side] > 0.5f && c->contacts[f - 1][side] < 0.5f) onsets.push_back({f, side});
    }
  }
  std::vector<double> cycles(n, 0.0);
  auto fill_constant = [&](int from, int to, double start) {  // frames [from, to]
    for (int f = from; f <= to; ++f) cycles[f] = start + (f - from) * o.idle_phase_hz / fps;
  };
  if (onsets.empty()) {
    fill_constant(0, n - 1, 0.0);
  } else {
    const int first = onsets[0].frame;
    const double first_value = onsets[0].side == 0 ? 0.0 : 0.5;
    // Backwards from the first onset at the idle rate.
    for (int f = 0; f <= first; ++f) cycles[f] = first_value - (first - f) * o.idle_phase_hz / fps;
    for (size_t i = 0; i + 1 < onsets.size(); ++i) {
      const Onset a = onsets[i], b = onsets[i + 1];
      const double base = a.side == b.side ? 1.0 : 0.5;
      const float gap = (b.frame - a.frame) / fps;
      double increment = base;
      if (gap > o.max_step_gap_s) increment = base + std::max(0.0, std::round(gap * o.idle_phase_hz - base));
      for (int f = a.frame; f <= b.frame; ++f)
        cycles[f] = cycles[a.frame] + increment * (f - a.frame) / std::max(1, b.frame - a.frame);
    }
    fill_constant(onsets.back().frame, n - 1, cycles[onsets.back().frame]);
  }
  c->phase.resize(n);
  c->phase_delta.resize(n);
  for (int f = 0; f < n; ++f) {
    c->phase[f] = static_cast<float>(cycles[f] - std::floor(cycles[f]));
    c->phase_delta[f] = f + 1 < n ? static_cast<float>(cycles[f + 1] - cycles[f]) : (f > 0 ? c->phase_delta[f - 1] : 0.0f);
  }
}

void LabelActions(const ClipAnnotation& a, const LabelOptions& o, LabelledClip* c) {
  const int n = c->FrameCount();
  const float fps = c->clip.fps;
  // Speed over a window, not per frame: the pelvis sways by a centimetre a frame even standing.
  const int half = std::max(1, static_cast<int>(o.action_smoothing_s * fps));
  c->actions.assign(n, {});
  for (int f = 0; f < n; ++f) {
    const int a0 = std::max(0, f - half), a1 = std::min(n - 1, f + half);
    const float speed = a1 > a0 ? (c->roots[a1].position - c->roots[a0].position).norm() * fps / (a1 - a0) : 0.0f;
    const float walk = Smoothstep(speed, o.walk_speed_low, o.walk_speed_high);
    float sit = 0.0f, lie = 0.0f;
    for (const ActionRange& r : a.ranges) {
      float& value = r.action == lnsm::kSit ? sit : lie;
      value = std::max(value, r.ValueAt(f));
    }
    const float interacting = std::min(1.0f, sit + lie);
    c->actions[f] = {(1.0f - walk) * (1.0f - interacting), walk * (1.0f - interacting), sit, lie};
    if (sit + lie > 1.0f) c->actions[f][lnsm::kSit] = sit / (sit + lie), c->actions[f][lnsm::kLie] = lie / (sit + lie);
  }
}

}  // namespace

Status LabelClip(const ClipAnnotation& annotation, const LabelOptions& options, LabelledClip* c) {
  const int n = c->FrameCount();
  if (n < 2) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, c->name + ": fewer than 2 frames");
  if (c->clip.skeleton.JointCount() != lnsm::kJoints)
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, c->name + ": not on the canonical skeleton");
  c->positions.resize(static_cast<size_t>(n) * lnsm::kJoints);
  c->rotations.resize(static_cast<size_t>(n) * lnsm::kJoints);
  c->roots.resize(n);
  for (int f = 0; f < n; ++f) {
    std::span<Quat> r(c->rotations.data() + f * lnsm::kJoints, lnsm::kJoints);
    std::span<Vec3> p(c->positions.data() + f * lnsm::kJoints, lnsm::kJoints);
    if (!ClipFrameForwardKinematics(c->clip, f, r, p))
      return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, c->name + ": forward kinematics failed");
    c->roots[f] = lnsm::RootFrameFromPose(p);
  }
  LabelContacts(options, c);
  LabelPhase(options, c);
  LabelActions(annotation, options, c);
  c->goal_frame = annotation.goal_frame;
  c->goal_until = -1;
  if (annotation.HasGoal()) {
    // The goal holds while the clip heads for or holds the interaction; it ends when the
    // character starts to leave (the range's RELEASE).
    const ActionRange* range = &annotation.ranges.front();
    for (const ActionRange& r : annotation.ranges)
      if (r.start <= annotation.goal_frame && annotation.goal_frame <= r.HoldEnd(n)) range = &r;
    c->goal_action = range->action;
    c->goal_until = range->HoldEnd(n);
  }
  return Status::Ok();
}

}  // namespace roam::sdk
