// What every fuzz target asserts beyond "no crash": a parser either fails with an error code
// and a message, or returns output that keeps the invariants its header documents. A broken
// invariant aborts, so libFuzzer records the input like any other crash.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "common/status.h"
#include "geometry/mesh.h"
#include "motion/clip.h"

namespace roam::fuzz {

[[noreturn]] inline void Fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

#define ROAM_FUZZ_CHECK(cond)                   \
  do {                                          \
    if (!(cond)) ::roam::fuzz::Fail(#cond);     \
  } while (0)

inline std::string_view Text(const uint8_t* data, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Errors are negative codes with a sentence; the statuses (> 0) are never a parser's answer.
inline void CheckStatus(const Status& status) {
  ROAM_FUZZ_CHECK(status.code <= 0);
  if (!status.ok()) ROAM_FUZZ_CHECK(!status.message.empty());
}

inline void CheckSkeleton(const Skeleton& s) {
  const size_t n = s.parents.size();
  ROAM_FUZZ_CHECK(n > 0);
  ROAM_FUZZ_CHECK(s.joint_names.size() == n && s.rest_offsets.size() == n && s.is_end_site.size() == n);
  ROAM_FUZZ_CHECK(s.parents[0] == -1);
  for (size_t j = 1; j < n; ++j) ROAM_FUZZ_CHECK(s.parents[j] >= 0 && static_cast<size_t>(s.parents[j]) < j);
  for (const math::Vec3& offset : s.rest_offsets) ROAM_FUZZ_CHECK(offset.allFinite());
}

inline void CheckClip(const Clip& clip) {
  CheckSkeleton(clip.skeleton);
  const size_t joints = clip.skeleton.parents.size();
  const size_t frames = clip.root_translations.size();
  ROAM_FUZZ_CHECK(std::isfinite(clip.fps) && clip.fps > 0.0f);
  ROAM_FUZZ_CHECK(clip.local_rotations.size() == frames * joints);
  ROAM_FUZZ_CHECK(clip.local_translations.empty() || clip.local_translations.size() == frames * joints);
  for (const math::Vec3& t : clip.root_translations) ROAM_FUZZ_CHECK(t.allFinite());
  for (const math::Vec3& t : clip.local_translations) ROAM_FUZZ_CHECK(t.allFinite());
  for (const math::Quat& q : clip.local_rotations) {
    ROAM_FUZZ_CHECK(q.coeffs().allFinite());
    ROAM_FUZZ_CHECK(std::fabs(q.squaredNorm() - 1.0f) < 1e-3f);  // rotations are unit quaternions
  }
}

inline void CheckMesh(const TriangleMesh& mesh) {
  ROAM_FUZZ_CHECK(mesh.indices.size() % 3 == 0);
  for (uint32_t index : mesh.indices) ROAM_FUZZ_CHECK(index < mesh.positions.size());
  for (const math::Vec3& p : mesh.positions) ROAM_FUZZ_CHECK(p.allFinite());
}

}  // namespace roam::fuzz
