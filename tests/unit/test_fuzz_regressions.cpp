// Inputs that the fuzz targets (tests/fuzz, docs/reliability.md "Fuzzing") showed to break
// the runtime, each pinned to the answer it gets since the fix. The inputs live in
// tests/data/fuzz/<target>/, where tests/fuzz/run_fuzz.sh also replays them under ASan and
// UBSan (the undefined behaviour itself is visible only there; this build checks the result).
#include <doctest/doctest.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "io/asf_amc_import.h"
#include "io/bvh_import.h"
#include "io/file_io.h"
#include "roam.h"
#include "test_paths.h"

namespace {

using roam::Status;

std::string FuzzInput(const std::string& target, const std::string& name) {
  std::string text;
  const Status status = roam::io::ReadWholeFile(roam::test::TestDataPath("fuzz/" + target + "/" + name), &text);
  REQUIRE_MESSAGE(status.ok(), status.message);
  return text;
}

roam::AsfSkeleton TinyAsf(float unit_scale) {
  std::string text;
  REQUIRE(roam::io::ReadWholeFile(roam::test::TestDataPath("motion/tiny.asf"), &text).ok());
  roam::AsfImportOptions options;
  options.unit_scale = unit_scale;
  roam::AsfSkeleton asf;
  const Status status = roam::ImportAsf(text, options, &asf);
  REQUIRE_MESSAGE(status.ok(), status.message);
  return asf;
}

bool AllFinite(const roam::Clip& clip) {
  for (const auto& t : clip.root_translations) if (!t.allFinite()) return false;
  for (const auto& o : clip.skeleton.rest_offsets) if (!o.allFinite()) return false;
  return true;
}

}  // namespace

// fuzz_amc: frame 9223372036854775807 followed by another frame made `frame_number + 1`
// overflow (signed, undefined) in the frame-sequence check.
TEST_CASE("fuzz regression: AMC frame number INT64_MAX followed by a frame is a parse error") {
  roam::Clip clip;
  const Status status = roam::ImportAmc(FuzzInput("amc", "int64_max_frame_number.amc"), TinyAsf(0.0f), 120.0f, &clip);
  CHECK(status.code == ROAM_ERROR_PARSE);
  CHECK(status.message.find("follows frame 9223372036854775807") != std::string::npos);
}

// fuzz_amc: a finite root translation (3.4e38) times the skeleton's length scale (100) was
// stored as +inf.
TEST_CASE("fuzz regression: AMC root translation that overflows at the unit scale is refused") {
  const std::string text = FuzzInput("amc", "root_translation_overflow_at_scale_100.amc");
  roam::Clip clip;
  const Status status = roam::ImportAmc(text, TinyAsf(100.0f), 120.0f, &clip);
  CHECK(status.code == ROAM_ERROR_PARSE);
  CHECK(status.message.find("overflows") != std::string::npos);
  CHECK(clip.root_translations.empty());
  // At the Acclaim units (0.0508 m per unit) the same value stays finite and is accepted.
  const Status acclaim = roam::ImportAmc(text, TinyAsf(0.0f), 120.0f, &clip);
  REQUIRE_MESSAGE(acclaim.ok(), acclaim.message);
  CHECK(AllFinite(clip));
}

// fuzz_asf: `:units length 1e-37` makes the metre scale 2.5e35, and a bone of length 1e30
// got an infinite End Site offset.
TEST_CASE("fuzz regression: ASF lengths that overflow at the unit scale are refused") {
  roam::AsfSkeleton asf;
  const Status status = roam::ImportAsf(FuzzInput("asf", "units_length_overflow.asf"), roam::AsfImportOptions{}, &asf);
  CHECK(status.code == ROAM_ERROR_PARSE);
  CHECK(status.message.find("overflow") != std::string::npos);
  CHECK(asf.bones.empty());
}

// fuzz_bvh: with unit_scale 100, a finite OFFSET (3.4e38) or position channel became +inf.
TEST_CASE("fuzz regression: BVH offsets and positions that overflow at the unit scale are refused") {
  for (const char* name : {"offset_overflow_at_scale_100.bvh", "position_overflow_at_scale_100.bvh"}) {
    CAPTURE(name);
    const std::string text = FuzzInput("bvh", name);
    roam::BvhImportOptions centimetres;
    centimetres.unit_scale = 100.0f;
    roam::Clip clip;
    const Status status = roam::ImportBvh(text, centimetres, &clip);
    CHECK(status.code == ROAM_ERROR_PARSE);
    CHECK(status.message.find("overflows") != std::string::npos);
    CHECK(clip.skeleton.parents.empty());
    // Unscaled, the same file is valid and stays finite.
    const Status plain = roam::ImportBvh(text, roam::BvhImportOptions{}, &clip);
    REQUIRE_MESSAGE(plain.ok(), plain.message);
    CHECK(AllFinite(clip));
  }
}

// fuzz_bvh: "Frame Time: 303.03333" gave fps 0.0033, which the snap to a whole rate turned
// into 0 fps.
TEST_CASE("fuzz regression: BVH with a Frame Time above 100 s keeps a positive frame rate") {
  roam::Clip clip;
  const Status status = roam::ImportBvh(FuzzInput("bvh", "frame_time_303s_fps_rounds_to_0.bvh"), roam::BvhImportOptions{}, &clip);
  REQUIRE_MESSAGE(status.ok(), status.message);
  CHECK(clip.fps == doctest::Approx(1.0 / 303.03333).epsilon(1e-5));
}

// fuzz_goal_submit: roam_goal_submit loaded desc->action = 7 (and category -1) through the
// C++ enum type, which is undefined behaviour for a value outside the enum's range; a C host
// may store any int there. The check now reads the field's bytes. The ABI lives in
// libroam.so, which this executable does not link: the test opens the one built next to it
// and skips when it has not been built (cmake --build build --target roam).
TEST_CASE("fuzz regression: roam_goal_submit refuses out-of-range enum values (through libroam.so)") {
  const std::filesystem::path library =
      std::filesystem::path(ROAM_TEST_OUTPUT_DIR).parent_path().parent_path() / "runtime" / "libroam.so";
  void* handle = std::filesystem::exists(library) ? dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL) : nullptr;
  if (handle == nullptr) {
    MESSAGE("skipped: " << library.string() << " is not built");
    return;
  }
  auto context_create = reinterpret_cast<decltype(&roam_context_create)>(dlsym(handle, "roam_context_create"));
  auto context_destroy = reinterpret_cast<decltype(&roam_context_destroy)>(dlsym(handle, "roam_context_destroy"));
  auto goal_submit = reinterpret_cast<decltype(&roam_goal_submit)>(dlsym(handle, "roam_goal_submit"));
  const bool found = context_create != nullptr && context_destroy != nullptr && goal_submit != nullptr;
  REQUIRE(found);

  // Submitting checks action and category before it looks at the object, so the tiny NDF of
  // the golden bundle is enough (no reference pairs needed).
  const std::string bundle = roam::test::TestDataPath("bundle/golden_v1.roam");
  roam_context_desc desc = roam_context_desc_default();
  desc.bundle_path = bundle.c_str();
  roam_context* ctx = nullptr;
  REQUIRE(context_create(&desc, &ctx) == ROAM_OK);
  for (const char* name : {"action_7", "category_minus_1"}) {
    CAPTURE(name);
    // The fuzz input's fields (tests/fuzz/fuzz_goal_submit.cpp): flags, object, action, category.
    const std::string input = FuzzInput("goal_submit", name);
    REQUIRE(input.size() >= 13);
    roam_goal_desc goal = roam_goal_desc_default();
    // Stored as a C host would: the int's bytes, never a C++ value of the enum type.
    std::memcpy(&goal.action, input.data() + 5, sizeof(int32_t));
    std::memcpy(&goal.category, input.data() + 9, sizeof(int32_t));
    roam_goal_ticket ticket{0};
    CHECK(goal_submit(ctx, &goal, &ticket) == ROAM_ERROR_INVALID_ARGUMENT);
    CHECK(ticket.id == 0);
  }
  // The valid values still pass those checks (0 = SIT by default, LIE, every category) and
  // stop at the next one: object {0} is not a handle.
  for (const int32_t action : {0, 1, 2}) {
    for (const int32_t category : {0, 1, 2, 3}) {
      CAPTURE(action);
      CAPTURE(category);
      roam_goal_desc goal = roam_goal_desc_default();
      std::memcpy(&goal.action, &action, sizeof action);
      std::memcpy(&goal.category, &category, sizeof category);
      roam_goal_ticket ticket{0};
      CHECK(goal_submit(ctx, &goal, &ticket) == ROAM_ERROR_INVALID_HANDLE);
    }
  }
  context_destroy(ctx);
  dlclose(handle);
}
