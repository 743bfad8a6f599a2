// Characters through the C ABI (docs/performance.md): roam_step with 1, 8 and 64 walking
// characters, one network frame per call, against the bare network step of bench_lnsm.cpp
// (the difference is the runtime around the network: inputs, decoding, blending, skeleton
// fit, foot IK, poses); the memory a character costs; the bundle's size and load time.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "roam.h"

namespace {

std::string BundlePath() { return std::string(ROAM_SDK_DIR) + "/models/roam_default.roam"; }

// Bytes the C heap holds now (glibc: small-block arena in use plus mmap'd blocks).
double HeapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

// Memory per character: the heap a context holds with room for 1 character and 1 created,
// against one with room for 64 and 64 created. The difference over 63 is what one character
// costs (its state, history and its share of the batch buffers); the first is the context
// with the models.
void BM_CharacterMemory(benchmark::State& state) {
  const std::string bundle = BundlePath();
  double context_bytes = 0, per_character = 0;
  for (auto _ : state) {
    double held[2] = {0, 0};
    const int counts[2] = {1, 64};
    for (int k = 0; k < 2; ++k) {
      const double before = HeapBytes();
      roam_context_desc desc = roam_context_desc_default();
      desc.bundle_path = bundle.c_str();
      desc.max_characters = static_cast<uint32_t>(counts[k]);
      roam_context* ctx = nullptr;
      if (roam_context_create(&desc, &ctx) != ROAM_OK) return state.SkipWithError("no context");
      for (int i = 0; i < counts[k]; ++i) {
        roam_character_desc cd = roam_character_desc_default();
        cd.position[0] = 1.5f * i;
        roam_character c{};
        if (roam_character_create(ctx, &cd, &c) != ROAM_OK) return state.SkipWithError("no character");
      }
      roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS);  // every buffer touched once
      held[k] = HeapBytes() - before;
      roam_context_destroy(ctx);
    }
    context_bytes = held[0];
    per_character = (held[1] - held[0]) / 63.0;
  }
  state.counters["context_MB"] = context_bytes / 1e6;
  state.counters["per_character_KB"] = per_character / 1e3;
}
BENCHMARK(BM_CharacterMemory)->Iterations(1)->Unit(benchmark::kMillisecond);

// The shipped bundle: its size on disk, and the time a context takes to read, verify and
// load it (both models).
void BM_BundleLoad(benchmark::State& state) {
  const std::string bundle = BundlePath();
  for (auto _ : state) {
    roam_context_desc desc = roam_context_desc_default();
    desc.bundle_path = bundle.c_str();
    roam_context* ctx = nullptr;
    if (roam_context_create(&desc, &ctx) != ROAM_OK) return state.SkipWithError("no context");
    roam_context_destroy(ctx);
  }
  state.counters["bundle_MB"] = static_cast<double>(std::filesystem::file_size(bundle)) / 1e6;
}
BENCHMARK(BM_BundleLoad)->Unit(benchmark::kMillisecond);

void BM_RoamStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  roam_context_desc desc = roam_context_desc_default();
  const std::string bundle = BundlePath();
  desc.bundle_path = bundle.c_str();
  desc.max_characters = static_cast<uint32_t>(n);
  roam_context* ctx = nullptr;
  if (roam_context_create(&desc, &ctx) != ROAM_OK) return state.SkipWithError("no context");
  for (int i = 0; i < n; ++i) {
    roam_character_desc cd = roam_character_desc_default();
    cd.position[0] = 1.5f * (i % 8), cd.position[2] = 1.5f * (i / 8);
    roam_character c{};
    if (roam_character_create(ctx, &cd, &c) != ROAM_OK) return state.SkipWithError("no character");
    roam_character_control walk = roam_character_control_default();
    walk.move_direction[0] = std::sin(0.7f * i), walk.move_direction[2] = std::cos(0.7f * i);
    walk.speed = 1.0f;
    walk.facing[0] = walk.move_direction[0], walk.facing[2] = walk.move_direction[2];
    roam_character_set_control(ctx, c, &walk);
  }
  for (int f = 0; f < 30; ++f) roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS);  // warm up into walking
  for (auto _ : state) roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS);
  state.counters["us_per_character"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  roam_context_destroy(ctx);
}
BENCHMARK(BM_RoamStep)->Arg(1)->Arg(8)->Arg(64)->Unit(benchmark::kMicrosecond);

}  // namespace
