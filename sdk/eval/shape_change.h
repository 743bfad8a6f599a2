// How far a goal pose moved from its reference pose, against how far the target object is
// from the reference object (paper §4 "Qualitative Results", the scatter over 100 chairs):
// both objects are put in a frame of their own (footprint centre on the floor, front along
// +Z), then the two poses are compared in those frames.
#pragma once
#include <span>

#include "gps/spd_energy.h"
#include "math/types.h"

namespace roam::sdk {

// An object's own frame: origin at the centre of its horizontal bounding box on its lowest
// point, yaw of its front (gps::BuildSeatRegion's backrest-facing front; 0 = +Z when it finds
// none, as for stools and benches).
struct ObjectFrame {
  math::Vec3 origin = math::Vec3::Zero();
  float yaw = 0.0f;  // radians about +Y
  math::Vec3 ToLocal(const math::Vec3& world) const;
};
Status ObjectFrameOf(std::span<const math::Vec3> cloud, ObjectFrame* out);

// Symmetric Chamfer distance: the mean of the two clouds' mean nearest-neighbour distances
// (metres). Brute force, O(|a|·|b|). ROAM_ERROR_INVALID_ARGUMENT for an empty cloud.
Status ChamferDistance(std::span<const math::Vec3> a, std::span<const math::Vec3> b, float* out);

struct PoseChange {
  float root_translation = 0.0f;  // metres, the hips in the object frames
  float root_orientation = 0.0f;  // radians, the geodesic angle between the pelvis rotations
  float joint_position = 0.0f;    // metres, mean over joints of the root-aligned positions
};
PoseChange MeasurePoseChange(const gps::SpdPose& pose, const ObjectFrame& frame, const gps::SpdPose& reference,
                             const ObjectFrame& reference_frame);

}  // namespace roam::sdk
