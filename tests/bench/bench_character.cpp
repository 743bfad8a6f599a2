// roam_step through the C ABI (docs/performance.md): 1, 8 and 64 walking characters, one
// network frame per call, against the bare network step of bench_lnsm.cpp. The difference is
// the runtime around the network: inputs, decoding, blending, skeleton fit, foot IK, poses.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "roam.h"

namespace {

void BM_RoamStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  roam_context_desc desc = roam_context_desc_default();
  const std::string bundle = std::string(ROAM_SDK_DIR) + "/models/roam_default.roam";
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
