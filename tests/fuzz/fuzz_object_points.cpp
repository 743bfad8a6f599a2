// roam_object_create with a point cloud from the fuzz bytes, through the C ABI (statically
// linked). Layout of an input:
//   byte  0      flags: 1 wrong struct_size, 2 desc NULL, 4 points NULL, 8 also a mesh_path,
//                16 out_object NULL, 32 a count from the out-of-range list below
//   bytes 1..4   point_count (mod kMaxFuzzPoints + 1, or an index into kHugeCounts)
//   bytes 5..8   point_stride (mod 64: 0 = packed, the rest valid or not)
//   bytes 9..24  yaw, translation x, y, z (floats, any bits)
//   the rest     the point bytes, repeated to fill the buffer
// The buffer holds exactly what the count and stride need ((count - 1) * stride + 12 bytes),
// so any read past it is an AddressSanitizer report. A created object is destroyed again,
// and destroying it twice must say the handle is stale.
//
// The context's bundle is tests/data/bundle/golden_v1.roam: a complete NDF with tiny widths
// (C = 2, K = 2, H = 3), so every line of the checks and of the encoder runs several hundred
// times faster than with the shipped network (whose widths only change matrix sizes). Set
// ROAM_FUZZ_BUNDLE=sdk/models/roam_default.roam to fuzz against the shipped one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_abi_common.h"

namespace {

// Clouds are encoded on the calling thread (O(N^2) k-NN): the bound keeps one input well
// under a millisecond. Larger clouds are covered by the tests; here the point is the checks.
constexpr uint32_t kMaxFuzzPoints = 128;
// Counts the library must refuse before reading a single point (the buffer stays small).
constexpr uint32_t kHugeCounts[] = {0, ROAM_OBJECT_MIN_POINTS - 1, ROAM_OBJECT_MAX_POINTS + 1, 0x80000000u, 0xFFFFFFFFu};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  roam::fuzz::SharedContext(ROAM_FUZZ_TEST_DATA_DIR "/bundle/golden_v1.roam");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  roam_context* ctx = roam::fuzz::SharedContext();
  roam::fuzz::FieldReader in(data, size);
  const uint8_t flags = in.Take<uint8_t>();
  const uint32_t count_raw = in.Take<uint32_t>();
  const uint32_t stride_raw = in.Take<uint32_t>();
  roam_object_desc desc = roam_object_desc_default();
  desc.yaw = in.Take<float>();
  for (float& t : desc.translation) t = in.Take<float>();

  const bool huge = (flags & 32) != 0;
  desc.point_count = huge ? kHugeCounts[count_raw % std::size(kHugeCounts)] : count_raw % (kMaxFuzzPoints + 1);
  desc.point_stride = stride_raw % 64;
  const size_t stride = desc.point_stride ? desc.point_stride : 3 * sizeof(float);
  // Only what a correct reader may touch; a huge count gets a token buffer it must not read.
  const size_t needed = huge || desc.point_count == 0 ? 16 : (desc.point_count - 1) * stride + 3 * sizeof(float);
  std::vector<uint8_t> buffer(needed);
  for (size_t i = 0; i < needed; ++i) buffer[i] = in.rest_size() ? in.rest()[i % in.rest_size()] : 0;
  // A buffer from new[] is aligned for float; reading the stride's bytes is the library's job.
  desc.points = (flags & 4) ? nullptr : reinterpret_cast<const float*>(buffer.data());
  if (flags & 8) desc.mesh_path = "/nonexistent/roam_fuzz.obj";
  if (flags & 1) desc.struct_size ^= 4;

  roam_object object{0xFFFFFFFFu};
  const roam_result r = roam_object_create(ctx, (flags & 2) ? nullptr : &desc, (flags & 16) ? nullptr : &object);
  roam::fuzz::CheckAbiError(ctx, r);
  if (r == ROAM_OK) {
    if (object.id == 0) std::abort();
    if (roam_object_destroy(ctx, object) != ROAM_OK) std::abort();
    if (roam_object_destroy(ctx, object) != ROAM_ERROR_INVALID_HANDLE) std::abort();
  } else {
    if (r > 0) std::abort();  // object creation has no "in progress" statuses
    // out_object is zeroed once the desc has been checked (struct size and pointers first).
    if (!(flags & 16) && !(flags & 2) && !(flags & 1) && object.id != 0) std::abort();
  }
  return 0;
}
