// Farthest-point sampling: a subset of a point cloud that covers its surface evenly. The NDF
// encodes this subset instead of the raw cloud (docs/ndf.md §4): an evenly spread subset
// barely changes from one random scan of an object to the next, where a random subset's
// pooled features change a lot. The one implementation: the runtime encoder and the trainer
// both call it.
#pragma once
#include <span>

#include "math/types.h"

namespace roam {

// Writes min(count, points.size()) indices into `indices` (which must hold that many):
// first the point farthest from the cloud's mean, then repeatedly the point farthest from
// everything chosen so far (squared Euclidean distance; ties by lower index). Depends only on
// distances, so the chosen set is the same after any rotation and translation of the cloud.
// `scratch` must hold points.size() floats. No allocation. Returns the number written.
int FarthestPointSample(std::span<const math::Vec3> points, int count, std::span<int> indices, std::span<float> scratch);

}  // namespace roam
