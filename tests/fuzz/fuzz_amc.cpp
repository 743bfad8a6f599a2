// AMC motion text -> ImportAmc against one fixed, valid ASF (tests/data/motion/tiny.asf:
// a root with six channels, bones with three, one and no dofs), read once at start-up with
// the Acclaim units (0.0508 m per unit) and with a direct scale of 100 (translations that
// overflow when scaled must be refused, not turned into infinities).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_checks.h"
#include "io/asf_amc_import.h"
#include "io/file_io.h"

namespace {

roam::AsfSkeleton LoadFixedAsf(float unit_scale) {
  roam::AsfSkeleton loaded;
  std::string text;
  roam::AsfImportOptions options;
  options.unit_scale = unit_scale;
  roam::Status status = roam::io::ReadWholeFile(ROAM_FUZZ_TEST_DATA_DIR "/motion/tiny.asf", &text);
  if (status.ok()) status = roam::ImportAsf(text, options, &loaded);
  if (!status.ok()) {
    std::fprintf(stderr, "fuzz_amc: cannot load the fixed ASF: %s\n", status.message.c_str());
    std::abort();
  }
  return loaded;
}

const roam::AsfSkeleton& FixedAsf(int which) {
  static const roam::AsfSkeleton acclaim = LoadFixedAsf(0.0f), scaled = LoadFixedAsf(100.0f);
  return which == 0 ? acclaim : scaled;
}

void Import(const uint8_t* data, size_t size, const roam::AsfSkeleton& asf) {
  roam::Clip clip;
  clip.fps = 7.0f;  // a marker: must survive a failed import
  const roam::Status status = roam::ImportAmc(roam::fuzz::Text(data, size), asf, 120.0f, &clip);
  roam::fuzz::CheckStatus(status);
  if (status.ok()) {
    roam::fuzz::CheckClip(clip);
    ROAM_FUZZ_CHECK(clip.skeleton.JointCount() == asf.skeleton.JointCount());
  } else {
    ROAM_FUZZ_CHECK(clip.fps == 7.0f && clip.local_rotations.empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FixedAsf(0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Import(data, size, FixedAsf(0));
  Import(data, size, FixedAsf(1));
  return 0;
}
