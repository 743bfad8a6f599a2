// roam-eval's four experiments (docs/results.md). Each writes its CSV into the run's folder
// and its figures into the run's summary (JSON); sdk/tools/report/eval_report.py plots them.
#pragma once
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/eval_objects.h"
#include "lnsm/lnsm_model.h"

namespace roam::sdk {

struct EvalRun {
  const ndf::NdfModel* model = nullptr;
  const lnsm::LnsmModel* motion = nullptr;
  std::vector<EvalObject> objects;
  std::filesystem::path out;
  uint64_t seed = 1;  // the Goal PE starts (the objects come from fixed test seeds)
  int threads = 2;    // solver threads per goal pose
  gps::SpdEnergy energy;
  nlohmann::json summary;
};

// The prepared pairs an ablation solves with (their queries depend on its query options).
using PairsOf = std::function<std::span<const gps::PreparedReference>(const Ablation&)>;

// 1. Every ablation on every object: solved, judged (penetration), simulated (stability);
// poses.csv, the success curves and their areas. `out`: [ablation][object].
Status RunAblations(EvalRun& run, std::vector<Ablation>& ablations, const PairsOf& pairs_of, std::vector<std::vector<GoalSample>>* out);
// 2. Robustness to shape change: each `full` pose against its reference pose, against the
// Chamfer distance between the objects; shape_change.csv.
Status RunShapeChange(EvalRun& run, const std::vector<GoalSample>& full);
// 3. Goal distance error (paper Table 2): `starts` approaches per object to its `full` pose,
// with and without bidirectional blending; goal_pe.csv.
Status RunGoalPe(EvalRun& run, const std::vector<GoalSample>& full, int starts);
// 4. Object rotation: the first `objects` objects turned every `step` degrees about +Y and
// solved again with `full_setting`, against their `full` pose turned the same way; rotation.csv.
Status RunRotation(EvalRun& run, const std::vector<GoalSample>& full, const Ablation& full_setting, std::span<const gps::PreparedReference> pairs,
                   int objects, int step);

}  // namespace roam::sdk
