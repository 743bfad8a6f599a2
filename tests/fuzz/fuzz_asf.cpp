// ASF skeleton text -> ImportAsf (in memory), with both unit rules (Acclaim inches divided by
// `:units length`, and a direct scale of 100). Success must give a consistent skeleton with
// finite offsets whose bones point at its joints.
#include <cstddef>
#include <cstdint>

#include "fuzz_checks.h"
#include "io/asf_amc_import.h"

namespace {

void CheckAsf(const roam::AsfSkeleton& asf) {
  roam::fuzz::CheckSkeleton(asf.skeleton);
  ROAM_FUZZ_CHECK(!asf.bones.empty());
  ROAM_FUZZ_CHECK(asf.bones.size() <= static_cast<size_t>(roam::kAsfMaxBones) + 1);
  ROAM_FUZZ_CHECK(std::isfinite(asf.length_scale) && asf.length_scale > 0.0f);
  for (const roam::AsfBone& bone : asf.bones) {
    ROAM_FUZZ_CHECK(bone.joint >= 0 && bone.joint < asf.skeleton.JointCount());
    ROAM_FUZZ_CHECK(bone.axis.coeffs().allFinite());
    ROAM_FUZZ_CHECK(bone.channels.size() <= 6);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (float unit_scale : {0.0f, 100.0f}) {
    roam::AsfImportOptions options;
    options.unit_scale = unit_scale;
    roam::AsfSkeleton asf;
    const roam::Status status = roam::ImportAsf(roam::fuzz::Text(data, size), options, &asf);
    roam::fuzz::CheckStatus(status);
    if (status.ok()) {
      CheckAsf(asf);
    } else {
      ROAM_FUZZ_CHECK(asf.bones.empty() && asf.skeleton.parents.empty());
    }
  }
  return 0;
}
