// The canonical body as capsules: one radius per joint, a bone's capsule tapering from its
// parent's radius to its own. One definition for every user: the clearance term E_c
// (spd_energy.cpp), the evaluator's penetration measure and its ragdoll (sdk/eval).
#pragma once
#include <array>

#include "skeleton/canonical_skeleton.h"

namespace roam::gps {

// Metres, a 1.75 m adult: the pelvis and torso are thick, the limbs thinner. The three tips
// have none (fingertips and the top of the head may rest on a surface), so the bones that end
// in them carry no capsule and the head and hands are spheres at their joints.
inline constexpr std::array<float, kCanonicalJointCount> kCanonicalBodyRadius = {
    0.10f, 0.09f, 0.09f, 0.09f, 0.05f, 0.09f, 0.0f,     // hips, spine ×3, neck, head, head end
    0.05f, 0.045f, 0.04f, 0.035f, 0.0f,                  // left shoulder, arm, forearm, hand, hand end
    0.05f, 0.045f, 0.04f, 0.035f, 0.0f,                  // right
    0.08f, 0.05f, 0.04f, 0.03f, 0.02f,                   // left up leg (hip joint), knee, ankle, toe base, toe end
    0.08f, 0.05f, 0.04f, 0.03f, 0.02f};                  // right

// Whether the bone from joint j's parent to j carries a capsule (j has a radius and a parent).
inline bool HasBoneCapsule(int joint) {
  return kCanonicalBodyRadius[joint] > 0.0f && CanonicalSkeleton().parents[joint] >= 0;
}

}  // namespace roam::gps
