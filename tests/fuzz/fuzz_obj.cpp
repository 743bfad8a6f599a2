// OBJ text -> ImportObj (in memory), then, on success, the surface sampling that
// roam_object_create applies to a mesh file (geometry/surface_sampling.h), with 64 points.
#include <cstddef>
#include <cstdint>

#include "fuzz_checks.h"
#include "geometry/surface_sampling.h"
#include "io/obj_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  roam::TriangleMesh mesh;
  const roam::Status status = roam::ImportObj(roam::fuzz::Text(data, size), &mesh);
  roam::fuzz::CheckStatus(status);
  if (!status.ok()) {
    ROAM_FUZZ_CHECK(mesh.positions.empty() && mesh.indices.empty());  // "out is left empty on failure"
    return 0;
  }
  roam::fuzz::CheckMesh(mesh);
  ROAM_FUZZ_CHECK(!mesh.indices.empty());
  roam::SurfaceSamplingOptions sampling;
  sampling.count = 64;
  roam::PointCloud cloud;
  const roam::Status sampled = roam::SampleSurface(mesh, sampling, &cloud);
  roam::fuzz::CheckStatus(sampled);
  if (sampled.ok()) {
    ROAM_FUZZ_CHECK(cloud.points.size() == 64);
    for (const roam::math::Vec3& p : cloud.points) ROAM_FUZZ_CHECK(p.allFinite());
  }
  return 0;
}
