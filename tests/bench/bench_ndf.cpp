// NDF timings: encoding a 1500-point seat, descriptors and the descriptor-L1 gradient for a
// batch of queries, on one thread and split over two std::threads (the build has no OpenMP,
// so Eigen's own threading is off; each thread gets its own NdfQueryWorkspace).
#include <benchmark/benchmark.h>

#include <random>
#include <thread>
#include <vector>

#include "geometry/surface_sampling.h"
#include "ndf/ndf.h"

namespace {

using namespace roam;

void AppendBox(const math::Vec3& lo, const math::Vec3& hi, TriangleMesh* mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  for (int i = 0; i < 8; ++i) mesh->positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh->indices.insert(mesh->indices.end(), {base + f[0], base + f[1], base + f[2]});
}

// A chair (seat, backrest, four legs), as in the unit tests.
std::vector<math::Vec3> SeatCloud(int count) {
  TriangleMesh mesh;
  AppendBox({-0.22f, 0.42f, -0.22f}, {0.22f, 0.47f, 0.22f}, &mesh);
  AppendBox({-0.22f, 0.47f, -0.22f}, {0.22f, 0.95f, -0.18f}, &mesh);
  for (const float x : {-0.20f, 0.17f}) {
    for (const float z : {-0.20f, 0.17f}) AppendBox({x, 0.0f, z}, {x + 0.03f, 0.42f, z + 0.03f}, &mesh);
  }
  PointCloud cloud;
  if (!SampleSurface(mesh, {count, 1}, &cloud).ok()) std::abort();
  return cloud.points;
}

ndf::NdfModel Model(int hidden) {
  ndf::NdfModel model;
  model.config.hidden = hidden;
  if (hidden == 256) model.config.latent = 128;  // the paper-like decoder of DESIGN.md's reference figure
  model.weights.InitRandom(model.config, 1, 1.7f);
  return model;
}

std::vector<math::Vec3> Queries(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 0.25f);
  std::vector<math::Vec3> queries;
  for (int i = 0; i < count; ++i) queries.emplace_back(normal(rng), 0.5f + normal(rng), normal(rng));
  return queries;
}

// Arg 0: cloud size; arg 1: the model's encode_points (0 = every point; the shipped model
// reduces to 512 by farthest-point sampling, docs/ndf.md §4).
void BM_NdfEncode(benchmark::State& state) {
  ndf::NdfModel model = Model(128);
  model.config.encode_points = static_cast<int>(state.range(1));
  model.config.pooled_normalisation = model.config.latent_normalisation = state.range(1) > 0;
  const std::vector<math::Vec3> cloud = SeatCloud(static_cast<int>(state.range(0)));
  ndf::NdfEncodeWorkspace ws;
  if (!ws.Prepare(model.config, static_cast<int>(cloud.size())).ok()) std::abort();
  ndf::ObjectLatent latent;
  ndf::NdfEncodeJob job{&model, cloud, &ws, &latent};
  for (auto _ : state) {
    if (!job.Run().ok()) std::abort();
    benchmark::DoNotOptimize(latent.z.data());
  }
}
BENCHMARK(BM_NdfEncode)->Args({1500, 0})->Args({1500, 512})->Unit(benchmark::kMillisecond);

// One goal-pose iteration's NDF work: descriptors + ∂E/∂q for `count` queries.
struct GradientSetup {
  ndf::NdfModel model;
  ndf::ObjectLatent latent;
  std::vector<math::Vec3> queries;
  std::vector<float> reference;
  std::vector<math::Vec3> gradient;

  GradientSetup(int hidden, int count) : model(Model(hidden)), queries(Queries(count, 2)), gradient(count) {
    if (!ndf::EncodeCloud(model, SeatCloud(1500), &latent).ok()) std::abort();
    // ψ_ref: descriptors of other points, as a reference pose would give.
    const std::vector<math::Vec3> other = Queries(count, 3);
    ndf::NdfQueryWorkspace ws;
    if (!ws.Prepare(model.config, count).ok()) std::abort();
    reference.resize(static_cast<size_t>(count) * model.config.DescriptorDim());
    ndf::NdfEvaluateJob job;
    job.model = &model;
    job.latent = &latent;
    job.queries = other;
    job.workspace = &ws;
    job.descriptors = reference;
    if (!job.Run().ok()) std::abort();
  }

  // The job for queries [begin, begin+n).
  ndf::NdfDescriptorGradientJob Job(int begin, int n, ndf::NdfQueryWorkspace* ws, float* loss) {
    const size_t D = static_cast<size_t>(model.config.DescriptorDim());
    ndf::NdfDescriptorGradientJob job;
    job.model = &model;
    job.latent = &latent;
    job.queries = std::span(queries).subspan(begin, n);
    job.reference = std::span<const float>(reference).subspan(begin * D, n * D);
    job.workspace = ws;
    job.loss = loss;
    job.gradient = std::span(gradient).subspan(begin, n);
    return job;
  }
};

void GradientBenchmark(benchmark::State& state, int hidden) {
  const int count = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  GradientSetup setup(hidden, count);
  const int half = threads == 2 ? count / 2 : count;
  ndf::NdfQueryWorkspace ws[2];
  float loss[2] = {0.0f, 0.0f};
  if (!ws[0].Prepare(setup.model.config, half).ok() || !ws[1].Prepare(setup.model.config, std::max(count - half, 1)).ok()) std::abort();
  const ndf::NdfDescriptorGradientJob first = setup.Job(0, half, &ws[0], &loss[0]);
  const ndf::NdfDescriptorGradientJob second = threads == 2 ? setup.Job(half, count - half, &ws[1], &loss[1]) : first;
  for (auto _ : state) {
    if (threads == 2) {
      // A thread per call, as a caller without a pool would do (its start-up is in the figure).
      std::thread helper([&] {
        if (!second.Run().ok()) std::abort();
      });
      if (!first.Run().ok()) std::abort();
      helper.join();
    } else if (!first.Run().ok()) {
      std::abort();
    }
    benchmark::DoNotOptimize(setup.gradient.data());
  }
  state.counters["us_per_query"] = benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Args: queries, threads.
void BM_NdfDescriptorGradient(benchmark::State& state) { GradientBenchmark(state, 128); }
BENCHMARK(BM_NdfDescriptorGradient)->Args({1, 1})->Args({350, 1})->Args({350, 2})->Args({1000, 1})->Args({1000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NdfDescriptorGradientWide(benchmark::State& state) { GradientBenchmark(state, 256); }
BENCHMARK(BM_NdfDescriptorGradientWide)->Args({350, 1})->Args({350, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// Descriptors (and logits) alone, no reverse pass.
void BM_NdfDescriptors(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  GradientSetup setup(128, count);
  ndf::NdfQueryWorkspace ws;
  if (!ws.Prepare(setup.model.config, count).ok()) std::abort();
  std::vector<float> descriptors(setup.reference.size()), logits(count);
  ndf::NdfEvaluateJob job;
  job.model = &setup.model;
  job.latent = &setup.latent;
  job.queries = setup.queries;
  job.workspace = &ws;
  job.descriptors = descriptors;
  job.logits = logits;
  for (auto _ : state) {
    if (!job.Run().ok()) std::abort();
    benchmark::DoNotOptimize(descriptors.data());
  }
}
BENCHMARK(BM_NdfDescriptors)->Arg(350)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
