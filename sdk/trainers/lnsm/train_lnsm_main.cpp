// roam-train-lnsm: trains the l-NSM motion network (issue 5, docs/lnsm.md) on the motion
// database (sdk/motiondb) with libtorch and writes it into a model bundle as "lnsm_default".
//   roam-train-lnsm --data ../shared/data --bundle FILE.roam [--steps 20000] [--batch 256]
//                   [--lr 5e-4] [--lr-min 1e-6] [--weight-decay 2.5e-3] [--dropout 0.3]
//                   [--encoder 256] [--gating 128] [--experts 10] [--expert 256]
//                   [--interaction-weight 4] [--max-clips N] [--seed 1] [--eval-every 1000]
//                   [--checkpoint FILE [--resume]] [--validation-clips A,B|none]
//                   [--expect-improvement]
// --expect-improvement fails (exit 3) unless the training loss (dropout off, the same samples)
// ends lower than it started: the CI smoke test on the bundled clip.
// --bundle adds the model to the file (replacing a model of the same name) or creates it.
// Deterministic for a seed on one machine and thread count.
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstring>
#include <filesystem>
#include <string>

#include "bundle/bundle_io.h"
#include "common/checkpoint.h"
#include "console/progress.h"
#include "common/tensor_data.h"
#include "lnsm/lnsm_dataset.h"
#include "lnsm/lnsm_net.h"
#include "lnsm/lnsm_network.h"
#include "roam.h"

namespace roam::train {
namespace {

struct Options {
  std::string data, annotations = ROAM_MOTIONDB_ANNOTATIONS, bundle, checkpoint, name = "lnsm_default";
  int64_t steps = 20000;
  int batch = 256, encoder = 256, gating = 128, experts = 10, expert = 256, max_clips = 0, eval_every = 1000;
  double lr = 5e-4, lr_min = 1e-6, weight_decay = 2.5e-3, dropout = 0.3, interaction_weight = 4.0;
  uint64_t seed = 1;
  bool resume = false, expect_improvement = false;
  std::string validation_clips;  // empty: the database default; "none": no held-out clip
};

int Usage() {
  std::fprintf(stderr, "usage: roam-train-lnsm --data DIR --bundle FILE [options] (see the header of train_lnsm_main.cpp)\n");
  return 2;
}

bool Parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--resume" || a == "--expect-improvement") {
      (a == "--resume" ? o->resume : o->expect_improvement) = true;
      continue;
    }
    if (i + 1 >= argc) return false;
    const char* v = argv[++i];
    if (a == "--data") o->data = v;
    else if (a == "--annotations") o->annotations = v;
    else if (a == "--bundle") o->bundle = v;
    else if (a == "--checkpoint") o->checkpoint = v;
    else if (a == "--name") o->name = v;
    else if (a == "--validation-clips") o->validation_clips = v;
    else if (a == "--steps") o->steps = std::atoll(v);
    else if (a == "--batch") o->batch = std::atoi(v);
    else if (a == "--encoder") o->encoder = std::atoi(v);
    else if (a == "--gating") o->gating = std::atoi(v);
    else if (a == "--experts") o->experts = std::atoi(v);
    else if (a == "--expert") o->expert = std::atoi(v);
    else if (a == "--max-clips") o->max_clips = std::atoi(v);
    else if (a == "--eval-every") o->eval_every = std::max(1, std::atoi(v));
    else if (a == "--lr") o->lr = std::atof(v);
    else if (a == "--lr-min") o->lr_min = std::atof(v);
    else if (a == "--weight-decay") o->weight_decay = std::atof(v);
    else if (a == "--dropout") o->dropout = std::atof(v);
    else if (a == "--interaction-weight") o->interaction_weight = std::atof(v);
    else if (a == "--seed") o->seed = std::strtoull(v, nullptr, 10);
    else return false;
  }
  return !o->data.empty() && o->steps > 0 && o->batch > 0;
}

double LearningRate(const Options& o, int64_t step) {
  const int64_t warmup = std::min<int64_t>(500, o.steps / 20 + 1);
  if (step < warmup) return o.lr * (step + 1) / warmup;
  const double t = static_cast<double>(step - warmup) / std::max<int64_t>(1, o.steps - warmup);
  return o.lr_min + 0.5 * (o.lr - o.lr_min) * (1.0 + std::cos(M_PI * std::min(1.0, t)));
}

struct Evaluation {
  double loss = 0.0;             // MSE of the normalised output
  double position_error_cm = 0;  // mean next-frame joint position error, root frame
  double contact_accuracy = 0;
};

// Evaluation on up to `limit` evenly spaced samples of a normalised set (dropout off).
Evaluation Evaluate(LnsmNet& net, const LnsmSamples& s, const LnsmNormalisation& norm, int64_t limit) {
  torch::NoGradGuard no_grad;
  net->eval();
  const int64_t n = s.Count();
  const torch::Tensor index = torch::linspace(0, n - 1, std::min(n, limit)).to(torch::kLong);
  const torch::Tensor target = s.output.index_select(0, index);
  const torch::Tensor y = net->forward(s.frame.index_select(0, index), s.goal.index_select(0, index), s.gating.index_select(0, index));
  Evaluation e;
  e.loss = torch::mse_loss(y, target).item<double>();
  using namespace torch::indexing;
  const torch::Tensor raw_y = y * norm.output_std + norm.output_mean;
  const torch::Tensor raw_t = target * norm.output_std + norm.output_mean;
  const auto pose = [](const torch::Tensor& t) {
    return t.index({Slice(), Slice(lnsm::kOutPose, lnsm::kOutPose + lnsm::kJoints * lnsm::kJointFeatures)})
        .reshape({t.size(0), lnsm::kJoints, lnsm::kJointFeatures})
        .index({Slice(), Slice(), Slice(0, 3)});
  };
  e.position_error_cm = 100.0 * (pose(raw_y) - pose(raw_t)).norm(2, 2).mean().item<double>();
  const auto contacts = [](const torch::Tensor& t) { return t.index({Slice(), Slice(lnsm::kOutContacts, lnsm::kOutContacts + 2)}) > 0.5; };
  e.contact_accuracy = (contacts(raw_y) == contacts(raw_t)).to(torch::kFloat).mean().item<double>();
  net->train();
  return e;
}

// `count` evenly spaced raw input rows (frame | goal | gating) of a set, taken before it is
// normalised: the parity rows the runtime is checked against.
torch::Tensor ParityInputs(const LnsmSamples& raw, int count) {
  const torch::Tensor index = torch::linspace(0, raw.Count() - 1, count).to(torch::kLong);
  return torch::cat({raw.frame.index_select(0, index), raw.goal.index_select(0, index), raw.gating.index_select(0, index)}, 1);
}

// Stores the parity rows and what libtorch computes for them (denormalised).
void AddParity(LnsmNet& net, const torch::Tensor& inputs, const LnsmNormalisation& norm, bundle::ModelData* model) {
  torch::NoGradGuard no_grad;
  net->eval();
  const auto parts = inputs.split_with_sizes({lnsm::kFrameInputSize, lnsm::kGoalInputSize, lnsm::kGatingInputSize}, 1);
  const torch::Tensor y = net->forward((parts[0] - norm.frame_mean) / norm.frame_std, (parts[1] - norm.goal_mean) / norm.goal_std,
                                       (parts[2] - norm.gating_mean) / norm.gating_std) * norm.output_std + norm.output_mean;
  model->tensors.push_back(ToTensorData("parity.inputs", inputs));
  model->tensors.push_back(ToTensorData("parity.outputs", y));
}

// The runtime's Eigen step on the parity inputs against what libtorch stored.
double EigenParity(const bundle::ModelData& data) {
  lnsm::LnsmModel model;
  if (!lnsm::LoadLnsmModel(data, &model).ok() || model.parity_inputs.rows() == 0) return INFINITY;
  const int n = static_cast<int>(model.parity_inputs.rows());
  lnsm::LnsmWorkspace workspace;
  if (!workspace.Allocate(model, n).ok()) return INFINITY;
  const lnsm::LnsmInputRows rows = lnsm::LnsmInputRows::Split(model.parity_inputs);
  lnsm::RowMatrixXf out(n, lnsm::kOutputSize);
  const lnsm::LnsmStepJob job = rows.Job(model, &workspace, &out);
  if (!job.Run()) return INFINITY;
  return (out - model.parity_outputs).cwiseAbs().maxCoeff();
}

int Run(const Options& o) {
#if defined(__GLIBC__)
  // Every step allocates several 6 MB activations. Past glibc's mmap threshold each is a fresh
  // mmap + page faults + munmap: 40% of the time went to the kernel. Keep them on the heap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  torch::set_num_threads(2);  // Debian's libtorch defaults to 1
  torch::manual_seed(o.seed);
  sdk::MotionDatabaseOptions db_options;
  db_options.data_dir = o.data;
  db_options.annotation_dir = o.annotations;
  db_options.max_clips_per_dataset = o.max_clips;
  if (!o.validation_clips.empty()) {
    db_options.validation_clips.clear();
    db_options.validation_every = 0;
    for (size_t at = 0; o.validation_clips != "none" && at <= o.validation_clips.size();) {
      const size_t comma = std::min(o.validation_clips.find(',', at), o.validation_clips.size());
      db_options.validation_clips.push_back(o.validation_clips.substr(at, comma - at));
      at = comma + 1;
    }
  }
  sdk::MotionDatabase db;
  if (Status s = sdk::BuildMotionDatabase(db_options, &db); !s.ok()) {
    std::fprintf(stderr, "roam-train-lnsm: %s\n", s.message.c_str());
    return 1;
  }
  const char* names[] = {"idle", "walk", "sit", "lie"};
  std::printf("database: %d source clips, %zu with augmentation, %d frames\n", db.source_clips, db.clips.size(), db.TotalFrames());
  for (int a = 0; a < lnsm::kActionCount; ++a)
    std::printf("  %-4s %7.2f min recorded, %7.2f min after augmentation\n", names[a], db.source.minutes[a], db.augmented.minutes[a]);
  LnsmSamples train = BuildSamples(db, false, static_cast<float>(o.interaction_weight));
  LnsmSamples validation = BuildSamples(db, true, 1.0f);
  if (train.Count() == 0) return std::fprintf(stderr, "roam-train-lnsm: no training clips\n"), 1;
  if (validation.Count() == 0) {
    std::printf("no held-out clip: the validation figures below are on the training clips\n");
    validation = BuildSamples(db, false, 1.0f);
  }
  const LnsmNormalisation norm = ComputeNormalisation(train);
  const torch::Tensor parity_inputs = ParityInputs(validation, 8);  // index_select copies: raw rows
  Normalise(norm, &train);
  Normalise(norm, &validation);
  std::printf("samples: %lld training, %lld validation (split by clip)\n", static_cast<long long>(train.Count()),
              static_cast<long long>(validation.Count()));

  lnsm::LnsmConfig config;
  config.frame_input = lnsm::kFrameInputSize;
  config.goal_input = lnsm::kGoalInputSize;
  config.gating_input = lnsm::kGatingInputSize;
  config.output = lnsm::kOutputSize;
  config.encoder_hidden = o.encoder;
  config.gating_hidden = o.gating;
  config.experts = o.experts;
  config.expert_hidden = o.expert;
  if (Status s = config.Validate(); !s.ok()) return std::fprintf(stderr, "roam-train-lnsm: %s\n", s.message.c_str()), 2;
  LnsmNet net(config, o.dropout);
  torch::optim::AdamW adamw(net->parameters(), torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
  int64_t step = 0;
  if (o.resume && !o.checkpoint.empty() && std::filesystem::exists(o.checkpoint)) {
    step = LoadCheckpoint(o.checkpoint, net, adamw);
    std::fprintf(stderr, "resumed from %s at step %lld\n", o.checkpoint.c_str(), static_cast<long long>(step));
  }
  const Evaluation first = Evaluate(net, validation, norm, 8192);
  const Evaluation first_train = Evaluate(net, train, norm, 8192);
  std::printf("step %lld: validation loss %.4f, joint error %.2f cm\n", static_cast<long long>(step), first.loss, first.position_error_cm);

  sdk::ProgressBar progress(step, o.steps);
  double running = 0.0, last_train = 0.0;
  Evaluation last = first;
  torch::Tensor order;
  int64_t cursor = 0;
  for (; step < o.steps; ++step) {
    if (!order.defined() || cursor + o.batch > order.size(0)) {  // weighted draw of the next ~epoch
      order = torch::multinomial(train.weight, train.Count(), /*replacement=*/true);
      cursor = 0;
    }
    const torch::Tensor index = order.slice(0, cursor, cursor + o.batch);
    cursor += o.batch;
    for (auto& group : adamw.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(LearningRate(o, step));
    const torch::Tensor y = net->forward(train.frame.index_select(0, index), train.goal.index_select(0, index), train.gating.index_select(0, index));
    const torch::Tensor loss = torch::mse_loss(y, train.output.index_select(0, index));
    adamw.zero_grad();
    loss.backward();
    adamw.step();
    const double l = loss.item<double>();
    running = step == 0 ? l : 0.98 * running + 0.02 * l;
    last_train = running;
    if ((step + 1) % o.eval_every == 0 || step + 1 == o.steps) {
      last = Evaluate(net, validation, norm, 8192);
      progress.Finish();
      std::printf("step %lld: train loss %.4f, validation loss %.4f, joint error %.2f cm, contacts %.1f%%\n",
                  static_cast<long long>(step + 1), running, last.loss, last.position_error_cm, 100.0 * last.contact_accuracy);
      std::fflush(stdout);
      if (!o.checkpoint.empty()) SaveCheckpoint(o.checkpoint, net, adamw, step + 1);
    }
    progress.Update(step + 1, {{"loss", running}, {"val", last.loss}});
  }
  progress.Finish();
  const Evaluation final_train = Evaluate(net, train, norm, 8192);
  std::printf("training loss (dropout off, %lld samples) %.4f -> %.4f\n", static_cast<long long>(std::min<int64_t>(8192, train.Count())),
              first_train.loss, final_train.loss);
  if (o.expect_improvement && !(final_train.loss < first_train.loss))
    return std::fprintf(stderr, "roam-train-lnsm: the training loss did not go down\n"), 3;

  bundle::ModelData model = LnsmModelData(net, norm, o.name);
  AddParity(net, parity_inputs, norm, &model);
  const double parity = EigenParity(model);
  std::printf("Eigen runtime vs libtorch on the stored parity vectors: max |difference| %.2e\n", parity);
  if (!(parity <= 1e-4)) return std::fprintf(stderr, "roam-train-lnsm: Eigen and libtorch disagree\n"), 1;
  bundle::Config& md = model.metadata;
  md.SetString("training_data", "sdk/motiondb over ../shared/data/mocap: Bandai (CC BY-NC 4.0), CMU, HDM05 (CC BY-SA 3.0)");
  md.SetString("licence", "non-commercial (inherits Bandai Namco Research Motiondataset CC BY-NC 4.0)");
  for (int a = 0; a < lnsm::kActionCount; ++a) {
    md.SetFloat(std::string("minutes_recorded_") + names[a], db.source.minutes[a]);
    md.SetFloat(std::string("minutes_augmented_") + names[a], db.augmented.minutes[a]);
  }
  md.SetInt("seed", static_cast<int64_t>(o.seed));
  md.SetInt("steps", step);
  md.SetInt("batch", o.batch);
  md.SetFloat("lr", o.lr);
  md.SetFloat("weight_decay", o.weight_decay);
  md.SetFloat("dropout", o.dropout);
  md.SetFloat("interaction_weight", o.interaction_weight);
  md.SetInt("training_samples", train.Count());
  md.SetInt("validation_samples", validation.Count());
  md.SetFloat("train_loss", last_train);
  md.SetFloat("validation_loss", last.loss);
  md.SetFloat("validation_joint_error_cm", last.position_error_cm);
  md.SetFloat("validation_contact_accuracy", last.contact_accuracy);
  md.SetFloat("minutes", progress.ElapsedSeconds() / 60.0);
  std::printf("final: train loss %.4f, validation loss %.4f, joint error %.2f cm, contacts %.1f%% (%.1f min)\n", last_train, last.loss,
              last.position_error_cm, 100.0 * last.contact_accuracy, progress.ElapsedSeconds() / 60.0);

  if (o.bundle.empty()) return 0;
  bundle::ModelBundle out;
  if (std::filesystem::exists(o.bundle)) {
    if (Status s = bundle::ReadBundleFile(o.bundle, &out); !s.ok()) return std::fprintf(stderr, "roam-train-lnsm: %s\n", s.message.c_str()), 1;
  }
  out.sdk_version = ROAM_ABI_VERSION;
  std::erase_if(out.models, [&](const bundle::ModelData& m) { return m.name == o.name; });
  out.models.push_back(std::move(model));
  if (Status s = bundle::WriteBundleFile(out, o.bundle); !s.ok()) return std::fprintf(stderr, "roam-train-lnsm: %s\n", s.message.c_str()), 1;
  std::printf("wrote %s (model %s)\n", o.bundle.c_str(), o.name.c_str());
  return 0;
}

}  // namespace
}  // namespace roam::train

int main(int argc, char** argv) {
  roam::train::Options o;
  if (!roam::train::Parse(argc, argv, &o)) return roam::train::Usage();
  return roam::train::Run(o);
}
