// BVH text -> ImportBvh (in memory), at unit scale 1 and at 100 (a file in metres read as
// centimetres: scaling must not overflow into infinities). Success must give a consistent,
// finite clip; failure leaves *out as it was (bvh_import.h: "*out is written only on success").
#include <cstddef>
#include <cstdint>

#include "fuzz_checks.h"
#include "io/bvh_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (float unit_scale : {1.0f, 100.0f}) {
    roam::Clip clip;
    clip.fps = 7.0f;  // a marker: must survive a failed import
    roam::BvhImportOptions options;
    options.unit_scale = unit_scale;
    const roam::Status status = roam::ImportBvh(roam::fuzz::Text(data, size), options, &clip);
    roam::fuzz::CheckStatus(status);
    if (status.ok()) {
      roam::fuzz::CheckClip(clip);
    } else {
      ROAM_FUZZ_CHECK(clip.fps == 7.0f && clip.skeleton.parents.empty() && clip.local_rotations.empty());
    }
  }
  return 0;
}
