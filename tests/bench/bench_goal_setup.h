// What the goal-pose benchmarks share: the shipped bundle's NDF and `sit_chair` pair, and the
// test chair (tests/data/seats) as a 2000-point cloud, loaded once per process.
#pragma once
#include <cstdlib>
#include <string>

#include "geometry/surface_sampling.h"
#include "gps/goal_solver.h"
#include "io/gltf_mesh_import.h"

namespace roam::bench {

inline const std::string kBundle = std::string(ROAM_SDK_DIR) + "/models/roam_default.roam";
inline const std::string kChair = std::string(ROAM_TEST_DATA_DIR) + "/seats/chair_910000.obj";

struct GoalSetup {
  ndf::NdfModel model;
  gps::PreparedReference reference;
  std::vector<math::Vec3> cloud;

  GoalSetup() {
    gps::GoalReferenceSet refs;
    TriangleMesh mesh;
    PointCloud points;
    SurfaceSamplingOptions sampling;
    sampling.count = 2000;
    if (!gps::ReadGoalBundle(kBundle, &model, &refs).ok() ||
        !gps::PrepareReference(model, refs.references[0], refs.limits, {}, &reference).ok() || !ImportMeshFile(kChair, &mesh).ok() ||
        !SampleSurface(mesh, sampling, &points).ok()) {
      std::abort();
    }
    cloud = points.points;
  }
};

inline const GoalSetup& SharedGoalSetup() {
  static const GoalSetup setup;
  return setup;
}

}  // namespace roam::bench
