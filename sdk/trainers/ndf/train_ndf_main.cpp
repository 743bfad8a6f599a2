// roam-train-ndf: trains the object descriptor field (docs/ndf.md) on procedural seats
// (sdk/seats) with libtorch and writes it into a model bundle. Defaults in brackets are the
// shipped model's recipe; its exact command line is in docs/ndf-model-card.md.
//
//   roam-train-ndf --out FILE.roam [--steps 4500] [--batch 8] [--points 512] [--queries 2048]
//                  [--lr 3e-3] [--lr-min 1e-5] [--seed 1] [--checkpoint FILE] [--resume]
//                  [--minutes M] [--real-seats DIR] [--eval-every 250] [--eval-shapes 64]
//                  [--train-shapes N] [--near-sigma-narrow 0.025] [--near-sigma-wide 0.1]
//                  [--knn-k 16] [--no-pooled-normalisation] [--no-latent-normalisation]
//                  [--random-subset [--eval-points N]]
// Clouds are reduced to --points by farthest-point sampling, as the runtime does with the
// model's `encode_points`; --random-subset draws a random subset each step instead (and the
// model then encodes every point). --train-shapes 1 overfits one seat: a cheap check of a
// recipe change. The bundle holds the model (kind "ndf") and parity vectors (kind
// "ndf_parity") computed here by libtorch, which the Eigen runtime's tests reproduce.
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bundle/bundle_io.h"
#include "common/checkpoint.h"
#include "console/progress.h"
#include "io/gltf_mesh_import.h"
#include "ndf/ndf_data.h"
#include "ndf/ndf_export.h"
#include "ndf/ndf_net.h"
#include "roam.h"

namespace roam::train {
namespace {

// Defaults are the shipped model's recipe (docs/ndf-model-card.md).
struct Options {
  int64_t steps = 4500;
  int batch = 8;
  int points = 512;
  int queries = 2048;
  double lr = 3e-3;
  double lr_min = 1e-5;
  uint64_t seed = 1;
  std::string checkpoint;
  bool resume = false;
  double minutes = 0;  // 0: no time cap
  std::string real_seats;
  std::string out;
  int eval_every = 250;
  int eval_shapes = 64;
  int eval_points = 0;  // 0: encode validation clouds whole; N: subsample to N like training
  bool latent_normalisation = true;
  bool pooled_normalisation = true;
  int knn_k = 16;
  Subset subset = Subset::kFarthestPoint;  // --random-subset: a random subset each step instead (not what the runtime does)
  float near_sigma_narrow = 0.025f;  // the narrow near-surface band (normalised units)
  float near_sigma_wide = 0.1f;      // the wide near-surface band (normalised units)
  int64_t train_shapes = 0;  // 0: a fresh shape every draw; N: cycle through N shapes (N = 1 overfits one)
};

bool ParseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--resume") { o->resume = true; continue; }
    if (a == "--latent-normalisation") { o->latent_normalisation = true; continue; }
    if (a == "--pooled-normalisation") { o->pooled_normalisation = true; continue; }
    if (a == "--no-latent-normalisation") { o->latent_normalisation = false; continue; }
    if (a == "--no-pooled-normalisation") { o->pooled_normalisation = false; continue; }
    if (a == "--random-subset") { o->subset = Subset::kRandom; continue; }
    if (!(v = next())) { std::fprintf(stderr, "%s needs a value\n", a.c_str()); return false; }
    if (a == "--steps") o->steps = std::atoll(v);
    else if (a == "--batch") o->batch = std::atoi(v);
    else if (a == "--points") o->points = std::atoi(v);
    else if (a == "--queries") o->queries = std::atoi(v);
    else if (a == "--lr") o->lr = std::atof(v);
    else if (a == "--lr-min") o->lr_min = std::atof(v);
    else if (a == "--seed") o->seed = std::strtoull(v, nullptr, 10);
    else if (a == "--checkpoint") o->checkpoint = v;
    else if (a == "--minutes") o->minutes = std::atof(v);
    else if (a == "--real-seats") o->real_seats = v;
    else if (a == "--out") o->out = v;
    else if (a == "--eval-every") o->eval_every = std::atoi(v);
    else if (a == "--eval-shapes") o->eval_shapes = std::atoi(v);
    else if (a == "--eval-points") o->eval_points = std::atoi(v);
    else if (a == "--train-shapes") o->train_shapes = std::atoll(v);
    else if (a == "--near-sigma-narrow") o->near_sigma_narrow = static_cast<float>(std::atof(v));
    else if (a == "--knn-k") o->knn_k = std::atoi(v);
    else if (a == "--near-sigma-wide") o->near_sigma_wide = static_cast<float>(std::atof(v));
    else { std::fprintf(stderr, "unknown option %s\n", a.c_str()); return false; }
  }
  if (o->batch < 1 || o->points < 16 || o->knn_k < 1 || o->knn_k > o->points || o->queries < 1 || o->steps < 0 || !(o->lr > 0)) {
    std::fprintf(stderr, "bad option values\n");
    return false;
  }
  return true;
}

sdk::ExampleOptions ExampleOptionsFor(const Options& o, sdk::ExampleRotation rotation) {
  sdk::ExampleOptions e;
  e.query_count = o.queries;
  e.rotation = rotation;
  e.near_sigma_narrow = o.near_sigma_narrow;
  e.near_sigma_wide = o.near_sigma_wide;
  e.cloud.min_count = std::max(o.points, e.cloud.min_count);
  e.cloud.max_count = std::max(e.cloud.min_count, e.cloud.max_count);
  return e;
}

// IoU over all queries of a set (sum of intersections / sum of unions), accuracy, and the
// accuracy of always answering "empty" — accuracy alone says little for a sparse target.
// `uniform_iou` counts only the uniform queries: the volumetric IoU of occupancy networks.
struct Metrics {
  double iou = 0, accuracy = 0, empty_baseline = 0, uniform_iou = 0;
  double latent_spread = 0;  // mean sigma_3 / sigma_1 of the K x 3 latent; near 0: a flat latent
};

Metrics Evaluate(NdfNet& net, const std::vector<sdk::OccupancyExample>& examples, int points) {
  torch::NoGradGuard no_grad;
  net->eval();
  double intersection = 0, union_ = 0, correct = 0, empty = 0, total = 0, spread = 0;
  double uniform_intersection = 0, uniform_union = 0;
  for (const auto& e : examples) {
    const int count = points > 0 ? std::min(points, static_cast<int>(e.cloud.size())) : static_cast<int>(e.cloud.size());
    const NdfBatch b = StackExamples({e}, count, e.seed);
    const torch::Tensor latent = net->Encode(b.cloud);
    const torch::Tensor sv = torch::linalg_svdvals(latent[0]);
    spread += (sv[2] / sv[0].clamp_min(1e-12)).item<double>();
    const torch::Tensor predicted = net->Decode(latent, b.queries) > 0;
    const torch::Tensor truth = b.labels > 0.5;
    intersection += (predicted & truth).sum().item<double>();
    union_ += (predicted | truth).sum().item<double>();
    correct += (predicted == truth).sum().item<double>();
    empty += (~truth).sum().item<double>();
    total += static_cast<double>(truth.numel());
    const torch::Tensor uniform_predicted = predicted.slice(1, e.near_query_count), uniform_truth = truth.slice(1, e.near_query_count);
    uniform_intersection += (uniform_predicted & uniform_truth).sum().item<double>();
    uniform_union += (uniform_predicted | uniform_truth).sum().item<double>();
  }
  net->train();
  Metrics m;
  m.iou = union_ > 0 ? intersection / union_ : 1.0;
  m.accuracy = correct / total;
  m.empty_baseline = empty / total;
  m.uniform_iou = uniform_union > 0 ? uniform_intersection / uniform_union : 1.0;
  m.latent_spread = spread / static_cast<double>(examples.size());
  return m;
}

Status ProceduralSet(const Options& o, sdk::SeedSplit split, int count, std::vector<sdk::OccupancyExample>* out) {
  for (int i = 0; i < count; ++i) {
    sdk::OccupancyExample e;
    ROAM_RETURN_IF_ERROR(sdk::MakeProceduralExample(sdk::SeedOf(split, i), ExampleOptionsFor(o, sdk::ExampleRotation::kFull), &e));
    out->push_back(std::move(e));
  }
  return Status::Ok();
}

Status RealSeatSet(const Options& o, std::vector<sdk::OccupancyExample>* out) {
  std::vector<std::filesystem::path> files;
  ROAM_RETURN_IF_ERROR(sdk::ListSeatMeshes(o.real_seats, &files));
  for (size_t i = 0; i < files.size(); ++i) {
    TriangleMesh mesh;
    ROAM_RETURN_IF_ERROR(ImportMeshFile(files[i].string(), &mesh));
    sdk::OccupancyExample e;
    ROAM_RETURN_IF_ERROR(sdk::MakeMeshExample(mesh, 1000 + i, ExampleOptionsFor(o, sdk::ExampleRotation::kFull), &e));
    out->push_back(std::move(e));
  }
  return Status::Ok();
}

double LearningRate(const Options& o, int64_t step) {
  const int64_t warmup = std::min<int64_t>(200, o.steps / 10 + 1);
  if (step < warmup) return o.lr * (step + 1) / warmup;
  const double t = static_cast<double>(step - warmup) / std::max<int64_t>(1, o.steps - warmup);
  return o.lr_min + 0.5 * (o.lr - o.lr_min) * (1.0 + std::cos(M_PI * std::min(1.0, t)));
}

void AddMetrics(bundle::Config* metadata, const std::string& prefix, const Metrics& m) {
  metadata->SetFloat(prefix + "_iou", m.iou);
  metadata->SetFloat(prefix + "_accuracy", m.accuracy);
  metadata->SetFloat(prefix + "_empty_baseline", m.empty_baseline);
  metadata->SetFloat(prefix + "_uniform_iou", m.uniform_iou);
}

// Evaluates one set as the runtime encodes it, prints and records the figures under `key`;
// with `also_whole` again with whole clouds (printed and recorded under `key`_whole_cloud,
// which otherwise repeats the first figures).
void ReportSet(NdfNet& net, const std::vector<sdk::OccupancyExample>& set, const std::string& name, const std::string& detail,
               const std::string& key, int eval_points, bool also_whole, bundle::Config* metadata) {
  const Metrics m = Evaluate(net, set, eval_points);
  std::printf("%s %s: IoU %.4f (uniform queries %.4f), accuracy %.4f, all-empty %.4f\n", name.c_str(), detail.c_str(), m.iou,
              m.uniform_iou, m.accuracy, m.empty_baseline);
  AddMetrics(metadata, key, m);
  const Metrics whole = also_whole ? Evaluate(net, set, 0) : m;
  if (also_whole) {
    std::printf("%s, whole clouds: IoU %.4f (uniform queries %.4f), accuracy %.4f\n", name.c_str(), whole.iou, whole.uniform_iou,
                whole.accuracy);
  }
  AddMetrics(metadata, key + "_whole_cloud", whole);
}

int Run(const Options& o) {
  torch::manual_seed(static_cast<uint64_t>(o.seed));
  torch::set_num_threads(2);  // Debian's libtorch defaults to 1
  NdfSizes sizes;
  sizes.latent_normalisation = o.latent_normalisation;
  sizes.pooled_normalisation = o.pooled_normalisation;
  sizes.knn_k = o.knn_k;
  // The runtime reduces clouds the same way; with --random-subset it encodes every point.
  sizes.encode_points = o.subset == Subset::kFarthestPoint ? o.points : 0;
  NdfNet net{sizes};
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.lr));

  int64_t step = 0;
  if (o.resume && !o.checkpoint.empty() && std::filesystem::exists(o.checkpoint)) {
    step = LoadCheckpoint(o.checkpoint, net, adam);
    std::fprintf(stderr, "resumed from %s at step %lld\n", o.checkpoint.c_str(), static_cast<long long>(step));
  }

  std::vector<sdk::OccupancyExample> validation, real;
  if (Status s = ProceduralSet(o, sdk::SeedSplit::kValidation, o.eval_shapes, &validation); !s.ok()) {
    std::fprintf(stderr, "validation set: %s\n", s.message.c_str());
    return 1;
  }
  if (!o.real_seats.empty()) {
    if (Status s = RealSeatSet(o, &real); !s.ok()) {
      std::fprintf(stderr, "real seats: %s\n", s.message.c_str());
      return 1;
    }
  }

  // Validation encodes what the runtime would: the farthest-point subset of --points, or
  // (--random-subset) every point unless --eval-points says otherwise.
  const int eval_points = o.subset == Subset::kFarthestPoint ? o.points : o.eval_points;
  sdk::ProgressBar progress(step, o.steps);
  double loss_ema = 0, acc_ema = 0;
  std::vector<sdk::OccupancyExample> examples(o.batch);
  const sdk::ExampleOptions train_options = ExampleOptionsFor(o, sdk::ExampleRotation::kFull);
  double data_ms = 0, compute_ms = 0;  // running means, shown so a slow phase is obvious
  for (; step < o.steps; ++step) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < o.batch; ++b) {
      int64_t draw = step * o.batch + b;
      if (o.train_shapes > 0) draw %= o.train_shapes;
      const uint64_t seed = sdk::SeedOf(sdk::SeedSplit::kTrain, (o.seed << 24) + draw);
      if (Status s = sdk::MakeProceduralExample(seed, train_options, &examples[b]); !s.ok()) {
        std::fprintf(stderr, "\nexample %llu: %s\n", static_cast<unsigned long long>(seed), s.message.c_str());
        return 1;
      }
    }
    const NdfBatch batch = StackExamples(examples, o.points, o.seed * 7919 + step, o.subset);
    const auto t1 = std::chrono::steady_clock::now();
    for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(LearningRate(o, step));
    const torch::Tensor logits = net->Decode(net->Encode(batch.cloud), batch.queries);
    const torch::Tensor loss = torch::binary_cross_entropy_with_logits(logits, batch.labels);
    adam.zero_grad();
    loss.backward();
    adam.step();
    const auto t2 = std::chrono::steady_clock::now();

    const double accuracy = ((logits > 0) == (batch.labels > 0.5)).to(torch::kFloat32).mean().item<double>();
    const double w = step == 0 ? 1.0 : 0.02;
    loss_ema += w * (loss.item<double>() - loss_ema);
    acc_ema += w * (accuracy - acc_ema);
    data_ms += w * (std::chrono::duration<double, std::milli>(t1 - t0).count() - data_ms);
    compute_ms += w * (std::chrono::duration<double, std::milli>(t2 - t1).count() - compute_ms);
    progress.Update(step, {{"loss", loss_ema}, {"acc", acc_ema}, {"lr", LearningRate(o, step)}, {"data_ms", data_ms},
                           {"step_ms", compute_ms}});

    const bool out_of_time = o.minutes > 0 && progress.ElapsedSeconds() > o.minutes * 60.0;
    if ((step + 1) % o.eval_every == 0 || step + 1 == o.steps || out_of_time) {
      const Metrics m = Evaluate(net, validation, eval_points);
      std::fprintf(stderr, "\nstep %lld: validation IoU %.4f (uniform queries %.4f), accuracy %.4f (all-empty %.4f), latent spread %.3f\n",
                   static_cast<long long>(step + 1), m.iou, m.uniform_iou, m.accuracy, m.empty_baseline, m.latent_spread);
      if (!o.checkpoint.empty()) SaveCheckpoint(o.checkpoint, net, adam, step + 1);
    }
    if (out_of_time) {
      std::fprintf(stderr, "time cap of %.1f minutes reached at step %lld\n", o.minutes, static_cast<long long>(step + 1));
      ++step;
      break;
    }
  }
  progress.Finish();

  bundle::ModelBundle out;
  out.sdk_version = ROAM_ABI_VERSION;
  bundle::ModelData model = NdfModelData(net, "ndf_default");
  model.metadata.SetString("training_data", "procedural seats (sdk/seats), random SO(3) rotations, online");
  model.metadata.SetInt("seed", static_cast<int64_t>(o.seed));
  model.metadata.SetInt("steps", step);
  model.metadata.SetInt("batch", o.batch);
  model.metadata.SetInt("points", o.points);
  model.metadata.SetInt("queries", o.queries);
  model.metadata.SetFloat("lr", o.lr);
  model.metadata.SetFloat("minutes", progress.ElapsedSeconds() / 60.0);
  model.metadata.SetInt("eval_points", eval_points);
  model.metadata.SetInt("pooled_normalisation", o.pooled_normalisation ? 1 : 0);
  model.metadata.SetInt("latent_normalisation", o.latent_normalisation ? 1 : 0);
  model.metadata.SetFloat("near_sigma_narrow", o.near_sigma_narrow);
  model.metadata.SetFloat("near_sigma_wide", o.near_sigma_wide);
  // With --random-subset and --eval-points, also with every point of each cloud, as a host
  // would pass it (the runtime encodes what it gets).
  const bool also_whole = o.subset == Subset::kRandom && eval_points > 0;
  ReportSet(net, validation, "validation", "(" + std::to_string(o.eval_shapes) + " procedural seats)", "validation", eval_points,
            also_whole, &model.metadata);
  if (!real.empty()) {
    ReportSet(net, real, "real seats", "(" + std::to_string(real.size()) + " meshes)", "real_seats", eval_points, also_whole,
              &model.metadata);
  }
  out.models.push_back(std::move(model));
  out.models.push_back(NdfParityData(net, validation.front(), 64));

  if (o.out.empty()) return 0;
  if (Status s = bundle::WriteBundleFile(out, o.out); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message.c_str());
    return 1;
  }
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace
}  // namespace roam::train

int main(int argc, char** argv) {
  roam::train::Options options;
  if (!roam::train::ParseOptions(argc, argv, &options)) return 2;
  try {
    return roam::train::Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "roam-train-ndf: %s\n", e.what());
    return 1;
  }
}
