// roam-eval: the paper's experiments (§4, supplementary "Quantitative Ablation") on unseen
// objects, written as CSV + JSON, then plotted and tabulated (docs/results.md) by
// sdk/tools/report/eval_report.py.
//   roam-eval --bundle FILE.roam --out DIR [--seats DIR] [--procedural N] [--starts K]
//             [--rotation-objects M] [--rotation-step DEG] [--seed S] [--threads T] [--quick] [--no-report]
//             [--publish DOCS]   (the page and plots into DOCS/results.md and DOCS/images/results/)
// Objects: N procedural seats from the test seed split (never trained on) plus every OBJ of
// --seats (the 36 shared seats). Default N: 64 with --seats, 100 without; --quick: 3, one
// start, one rotated object at 90° steps. Everything random is drawn from --seed (default 1).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "console/progress.h"
#include "eval/experiments.h"
#include "seats/occupancy_dataset.h"

namespace {

using namespace roam;
using namespace roam::sdk;
namespace fs = std::filesystem;

const char* Arg(int argc, char** argv, const char* name, const char* fallback = nullptr) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], name)) return argv[i + 1];
  }
  return fallback;
}
bool Flag(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], name)) return true;
  }
  return false;
}

int Fail(const Status& s) {
  std::fprintf(stderr, "\nroam-eval: %s\n", s.message.c_str());
  return 1;
}

int Run(int argc, char** argv) {
  const char* bundle_path = Arg(argc, argv, "--bundle");
  const char* out_arg = Arg(argc, argv, "--out");
  if (bundle_path == nullptr || out_arg == nullptr) {
    std::fprintf(stderr, "usage: roam-eval --bundle FILE.roam --out DIR [--seats DIR] [--procedural N] [--starts K]\n"
                         "                 [--rotation-objects M] [--rotation-step DEG] [--seed S] [--threads T] [--quick] [--no-report]\n"
                         "                 [--publish DOCS]\n");
    return 2;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const fs::path out_dir(out_arg);
  fs::create_directories(out_dir);
  const bool quick = Flag(argc, argv, "--quick");
  const char* seats_dir = Arg(argc, argv, "--seats");
  const int procedural = std::stoi(Arg(argc, argv, "--procedural", quick ? "3" : seats_dir ? "64" : "100"));
  const int starts = std::stoi(Arg(argc, argv, "--starts", quick ? "1" : "2"));
  const int rotation_objects = std::stoi(Arg(argc, argv, "--rotation-objects", quick ? "1" : "10"));
  const int rotation_step = std::stoi(Arg(argc, argv, "--rotation-step", quick ? "90" : "30"));
  const uint64_t seed = std::stoull(Arg(argc, argv, "--seed", "1"));
  const int threads = std::stoi(Arg(argc, argv, "--threads", "2"));
  if (procedural < 0 || starts < 1 || rotation_objects < 0 || rotation_step < 1 || threads < 1) {
    return Fail(Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "--procedural and --rotation-objects must be >= 0; --starts, --rotation-step and --threads >= 1"));
  }

  ndf::NdfModel model;
  gps::GoalReferenceSet refs;
  lnsm::LnsmModel motion;
  if (Status s = gps::ReadGoalBundle(bundle_path, &model, &refs); !s.ok()) return Fail(s);
  if (Status s = lnsm::LoadLnsmModelFile(bundle_path, &motion); !s.ok()) return Fail(s);

  // The objects: test-split procedural seats, then the folder's.
  std::vector<EvalObject> objects;
  {
    std::vector<NamedSeat> seats;
    for (int i = 0; i < procedural; ++i) {
      std::vector<NamedSeat> one;
      if (Status s = ProceduralSeats(1, SeedOf(SeedSplit::kTest, i), "", &one); !s.ok()) return Fail(s);
      seats.push_back(std::move(one[0]));
    }
    std::vector<NamedSeat> shared;
    if (seats_dir) {
      if (Status s = LoadSeatFolder(seats_dir, &shared); !s.ok()) return Fail(s);
    }
    const size_t first_shared = seats.size();
    for (NamedSeat& s : shared) seats.push_back(std::move(s));
    if (seats.empty()) return Fail(Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "no objects: --procedural 0 and no --seats"));
    objects.resize(seats.size());
    std::printf("roam-eval: %zu objects (%zu procedural test seeds, %zu from %s), seed %llu, %d solver threads\n", seats.size(), first_shared,
                seats.size() - first_shared, seats_dir ? seats_dir : "-", static_cast<unsigned long long>(seed), threads);
    ProgressBar bar(0, static_cast<int64_t>(seats.size()));
    for (size_t i = 0; i < seats.size(); ++i) {
      if (Status s = PrepareEvalObject(model, std::move(seats[i]), i < first_shared ? "procedural" : "shared", math::Vec3::UnitZ(), &objects[i]); !s.ok()) return Fail(s);
      bar.Update(static_cast<int64_t>(i), {});
    }
    bar.Finish();
  }

  // The prepared pairs per query-sampling variant.
  std::vector<Ablation> ablations = PaperAblations();
  std::map<std::pair<bool, float>, std::vector<gps::PreparedReference>> prepared;
  for (const Ablation& a : ablations) {
    auto& set = prepared[{a.queries.limb_midpoints, a.queries.centre_jitter}];
    if (!set.empty()) continue;
    set.resize(refs.references.size());
    for (size_t i = 0; i < set.size(); ++i) {
      if (Status s = gps::PrepareReference(model, refs.references[i], refs.limits, a.queries, &set[i]); !s.ok()) return Fail(s);
    }
  }
  auto pairs_of = [&](const Ablation& a) -> std::span<const gps::PreparedReference> {
    return prepared.at({a.queries.limb_midpoints, a.queries.centre_jitter});
  };

  // The four experiments, on the full setting's poses where they need poses.
  EvalRun run;
  run.model = &model;
  run.motion = &motion;
  run.objects = std::move(objects);
  run.out = out_dir;
  run.seed = seed;
  run.threads = threads;
  std::vector<std::vector<GoalSample>> samples;
  if (Status s = RunAblations(run, ablations, pairs_of, &samples); !s.ok()) return Fail(s);
  if (Status s = RunShapeChange(run, samples[0]); !s.ok()) return Fail(s);
  if (Status s = RunGoalPe(run, samples[0], starts); !s.ok()) return Fail(s);
  if (Status s = RunRotation(run, samples[0], ablations[0], pairs_of(ablations[0]), rotation_objects, rotation_step); !s.ok()) return Fail(s);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  run.summary["run"] = {{"command", command}, {"seed", seed},           {"quick", quick},       {"objects", run.objects.size()},
                    {"procedural", procedural}, {"starts", starts}, {"threads", threads}, {"seconds", seconds}};
  std::ofstream(out_dir / "summary.json") << run.summary.dump(1) << "\n";
  std::printf("wrote %s (%.0f s)\n", (out_dir / "summary.json").c_str(), seconds);
  std::fflush(stdout);  // before the script's own output
  if (Flag(argc, argv, "--no-report")) return 0;
  // Debian's interpreter, which has python3-matplotlib (sdk/setup.sh), whatever PATH says.
  std::string report = std::string("/usr/bin/python3 ") + ROAM_EVAL_REPORT_SCRIPT + " '" + out_dir.string() + "'";
  if (const char* docs = Arg(argc, argv, "--publish")) report += std::string(" --publish '") + docs + "'";
  if (std::system(report.c_str()) != 0) return Fail(Status::Error(ROAM_ERROR_INTERNAL, "the report script failed: " + report));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {  // a number that does not parse, say
    std::fprintf(stderr, "roam-eval: %s\n", e.what());
    return 2;
  }
}
