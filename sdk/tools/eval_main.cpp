// roam-eval: the paper's experiments (§4, supplementary "Quantitative Ablation") on unseen
// objects, written as CSV + JSON, then plotted and tabulated (docs/results.md) by
// sdk/tools/report/eval_report.py.
//   roam-eval --bundle FILE.roam --out DIR [--seats DIR] [--procedural N] [--starts K]
//             [--rotation-objects M] [--rotation-step DEG] [--seed S] [--threads T] [--quick] [--no-report]
//             [--publish DOCS]   (the page and plots into DOCS/results.md and DOCS/images/results/)
// Objects: N procedural seats from the test seed split (never trained on) plus every OBJ of
// --seats (the 36 shared seats). Default N: 64 with --seats, 100 without; --quick: 3, one
// start, one rotated object at 90° steps. Everything random is drawn from --seed (default 1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "animation/approach_run.h"
#include "common/random.h"
#include "console/progress.h"
#include "eval/eval_objects.h"
#include "eval/success_curve.h"
#include "lnsm/lnsm_model.h"
#include "math/rotation.h"
#include "seats/occupancy_dataset.h"

namespace {

using namespace roam;
using namespace roam::sdk;
namespace fs = std::filesystem;
using math::Vec3;
using nlohmann::json;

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

// The curves' ranges: penetration up to 10 cm, drift up to 20 cm, 100 steps each.
constexpr float kPenetrationRange = 0.10f, kDriftRange = 0.20f;
constexpr int kCurveSteps = 100;

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}
double Pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = Mean(x), my = Mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx), syy += (y[i] - my) * (y[i] - my);
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

// A reference object in its own frame, at most 2000 points (every k-th): the Chamfer side.
std::vector<Vec3> LocalCloud(std::span<const Vec3> cloud, const ObjectFrame& frame) {
  const size_t stride = std::max<size_t>(1, cloud.size() / 2000);
  std::vector<Vec3> out;
  for (size_t i = 0; i < cloud.size(); i += stride) out.push_back(frame.ToLocal(cloud[i]));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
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
  if (procedural < 0 || starts < 0 || rotation_objects < 0 || rotation_step < 1 || threads < 1) {
    return Fail(Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "counts must be >= 0, --rotation-step and --threads >= 1"));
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
    objects.resize(seats.size());
    std::printf("roam-eval: %zu objects (%zu procedural test seeds, %zu from %s), seed %llu, %d solver threads\n", seats.size(), first_shared,
                seats.size() - first_shared, seats_dir ? seats_dir : "-", static_cast<unsigned long long>(seed), threads);
    ProgressBar bar(0, static_cast<int64_t>(seats.size()));
    for (size_t i = 0; i < seats.size(); ++i) {
      if (Status s = PrepareEvalObject(model, std::move(seats[i]), i < first_shared ? "procedural" : "shared", &objects[i]); !s.ok()) return Fail(s);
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

  // 1. Every ablation on every object: solved, judged, simulated.
  gps::SpdEnergy energy;
  std::vector<std::vector<GoalSample>> samples(ablations.size(), std::vector<GoalSample>(objects.size()));
  std::FILE* poses_csv = std::fopen((out_dir / "poses.csv").c_str(), "w");
  if (!poses_csv) return Fail(Status::Error(ROAM_ERROR_IO, "cannot write " + (out_dir / "poses.csv").string()));
  std::fprintf(poses_csv, "ablation,object,category,source,reference,plausible,body_penetration_cm,points_inside,max_penetration_cm,"
                          "hip_clearance_cm,lowest_foot_cm,facing_cos,torso_up,drift_mean_cm,drift_max_cm,energy,iterations,solve_ms\n");
  json summary;
  for (size_t a = 0; a < ablations.size(); ++a) {
    Ablation& ablation = ablations[a];
    ablation.options.threads = threads;
    std::fprintf(stderr, "ablation %zu/%zu: %s\n", a + 1, ablations.size(), ablation.name.c_str());
    ProgressBar bar(0, static_cast<int64_t>(objects.size()));
    std::vector<float> penetration, drift;
    std::vector<double> ms;
    int plausible = 0;
    for (size_t o = 0; o < objects.size(); ++o) {
      GoalSample& g = samples[a][o];
      if (Status s = SolveAndJudge(model, pairs_of(ablation), objects[o], "sit", ablation.options, &energy, &g); !s.ok()) return Fail(s);
      const GoalPoseMetrics& m = g.metrics;
      std::fprintf(poses_csv, "%s,%s,%s,%s,%s,%d,%.3f,%d,%.3f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.4f,%d,%.1f\n", ablation.name.c_str(),
                   objects[o].seat.name.c_str(), objects[o].seat.category.c_str(), objects[o].source.c_str(), g.reference->source.name.c_str(),
                   g.plausible ? 1 : 0, 100 * m.body_penetration, m.points_inside, 100 * m.max_penetration, 100 * m.hip_clearance,
                   100 * m.lowest_foot, m.facing_cos, m.torso_up, 100 * g.physics.mean_drift, 100 * g.physics.max_drift, g.result.energy,
                   g.result.iterations, g.solve_ms);
      penetration.push_back(m.body_penetration);
      drift.push_back(g.physics.mean_drift);
      ms.push_back(g.solve_ms);
      plausible += g.plausible;
      bar.Update(static_cast<int64_t>(o), {{"plausible", plausible}});
    }
    bar.Finish();
    const SuccessCurve pen = MakeSuccessCurve(penetration, kPenetrationRange, kCurveSteps);
    const SuccessCurve stable = MakeSuccessCurve(drift, kDriftRange, kCurveSteps);
    std::vector<double> pen_d(penetration.begin(), penetration.end()), drift_d(drift.begin(), drift.end());
    summary["ablations"].push_back({{"name", ablation.name},
                                    {"description", ablation.description},
                                    {"objects", objects.size()},
                                    {"plausible", plausible},
                                    {"penetration_auc", pen.area},
                                    {"stability_auc", stable.area},
                                    {"penetration_median_cm", 100 * Quantile(pen_d, 0.5)},
                                    {"drift_median_cm", 100 * Quantile(drift_d, 0.5)},
                                    {"solve_ms_median", Quantile(ms, 0.5)},
                                    {"solve_ms_p90", Quantile(ms, 0.9)},
                                    {"penetration_curve", pen.fractions},
                                    {"stability_curve", stable.fractions}});
    std::printf("%-20s plausible %3d/%zu  penetration AUC %.3f (median %.1f cm)  stability AUC %.3f (median drift %.1f cm)  solve %.0f ms median\n",
                ablation.name.c_str(), plausible, objects.size(), pen.area, 100 * Quantile(pen_d, 0.5), stable.area,
                100 * Quantile(drift_d, 0.5), Quantile(ms, 0.5));
  }
  std::fclose(poses_csv);
  summary["curves"] = {{"penetration_max_cm", 100 * kPenetrationRange}, {"drift_max_cm", 100 * kDriftRange}, {"steps", kCurveSteps}};
  const std::vector<GoalSample>& full = samples[0];

  // 2. Robustness to shape change: each object against the reference object of its pair.
  {
    std::FILE* csv = std::fopen((out_dir / "shape_change.csv").c_str(), "w");
    std::fprintf(csv, "object,category,source,reference,chamfer_cm,root_translation_cm,root_orientation_deg,joint_position_cm\n");
    std::map<const gps::PreparedReference*, std::pair<ObjectFrame, std::vector<Vec3>>> reference_side;
    std::vector<double> chamfer, translation, orientation, joints;
    for (size_t o = 0; o < objects.size(); ++o) {
      const gps::PreparedReference* r = full[o].reference;
      auto it = reference_side.find(r);
      if (it == reference_side.end()) {
        ObjectFrame frame;
        if (Status s = ObjectFrameOf(r->source.cloud, &frame); !s.ok()) return Fail(s);
        it = reference_side.emplace(r, std::make_pair(frame, LocalCloud(r->source.cloud, frame))).first;
      }
      float d = 0.0f;
      if (Status s = ChamferDistance(LocalCloud(objects[o].cloud.points, objects[o].frame), it->second.second, &d); !s.ok()) return Fail(s);
      const PoseChange c = MeasurePoseChange(full[o].result.pose, objects[o].frame, r->source.pose, it->second.first);
      std::fprintf(csv, "%s,%s,%s,%s,%.2f,%.2f,%.2f,%.2f\n", objects[o].seat.name.c_str(), objects[o].seat.category.c_str(), objects[o].source.c_str(),
                   r->source.name.c_str(), 100 * d, 100 * c.root_translation, c.root_orientation * math::kRadToDeg, 100 * c.joint_position);
      chamfer.push_back(d), translation.push_back(c.root_translation), orientation.push_back(c.root_orientation), joints.push_back(c.joint_position);
    }
    std::fclose(csv);
    summary["shape_change"] = {{"pearson_root_translation", Pearson(chamfer, translation)},
                               {"pearson_root_orientation", Pearson(chamfer, orientation)},
                               {"pearson_joint_position", Pearson(chamfer, joints)},
                               {"chamfer_median_cm", 100 * Quantile(chamfer, 0.5)},
                               {"root_translation_median_cm", 100 * Quantile(translation, 0.5)},
                               {"root_orientation_median_deg", Quantile(orientation, 0.5) * math::kRadToDeg},
                               {"joint_position_median_cm", 100 * Quantile(joints, 0.5)}};
  }

  // 3. Goal distance error (paper Table 2) from the full setting's goal poses.
  {
    std::FILE* csv = std::fopen((out_dir / "goal_pe.csv").c_str(), "w");
    std::fprintf(csv, "object,category,source,start,distance_m,azimuth_deg,facing_off_deg,blending,approach_frame,settled_frame,"
                      "hip_pe_cm,hand_pe_cm,avg_pe_cm,skate_cm_s\n");
    std::fprintf(stderr, "Goal PE: %zu objects x %d starts, with and without blending\n", objects.size(), starts);
    ProgressBar bar(0, static_cast<int64_t>(objects.size()));
    std::map<std::string, std::vector<double>> pe;  // "<source>/<blend>/<hip|hand|avg|settled|skate>"
    for (size_t o = 0; o < objects.size(); ++o) {
      const control::Goal goal = GoalFromPose(full[o].result.pose, lnsm::kSit);
      for (int k = 0; k < starts; ++k) {
        const ApproachStart from = DrawApproachStart(goal, Vec3::UnitZ(), Xoshiro256::Derive(seed, NameSeed(objects[o].seat.name) + k));
        for (int blend = 1; blend >= 0; --blend) {
          ApproachOptions options;
          options.start = from.position;
          options.start_yaw = from.yaw;
          options.bidirectional_blending = blend == 1;
          ApproachResult r;
          if (Status s = RunApproach(motion, goal, objects[o].cloud.points, options, &r); !s.ok()) return Fail(s);
          std::fprintf(csv, "%s,%s,%s,%d,%.2f,%.1f,%.1f,%d,%d,%d,%.2f,%.2f,%.2f,%.2f\n", objects[o].seat.name.c_str(),
                       objects[o].seat.category.c_str(), objects[o].source.c_str(), k, from.distance, from.azimuth_deg, from.facing_off_deg,
                       blend, r.approach_frame, r.settled_frame, 100 * r.hip_pe, 100 * r.hand_pe, 100 * r.avg_pe, 100 * r.MeanSkate());
          for (const std::string& source : {objects[o].source, std::string("all")}) {
            const std::string key = source + "/" + (blend ? "blending" : "no_blending") + "/";
            pe[key + "hip"].push_back(100 * r.hip_pe);
            pe[key + "hand"].push_back(100 * r.hand_pe);
            pe[key + "avg"].push_back(100 * r.avg_pe);
            pe[key + "settled"].push_back(r.settled_frame >= 0);
            pe[key + "skate"].push_back(100 * r.MeanSkate());
          }
        }
      }
      bar.Update(static_cast<int64_t>(o), {});
    }
    bar.Finish();
    std::fclose(csv);
    for (const auto& [key, values] : pe) {
      const size_t a = key.find('/'), b = key.rfind('/');
      summary["goal_pe"][key.substr(0, a)][key.substr(a + 1, b - a - 1)][key.substr(b + 1)] = Mean(values);
      summary["goal_pe"][key.substr(0, a)][key.substr(a + 1, b - a - 1)]["runs"] = values.size();
    }
    for (const char* blend : {"blending", "no_blending"}) {
      const json& g = summary["goal_pe"]["all"][blend];
      std::printf("Goal PE %-11s over %d runs: hip %.2f cm, hand %.2f cm, avg %.2f cm, settled %.0f%%\n", blend, g["runs"].get<int>(),
                  g["hip"].get<double>(), g["hand"].get<double>(), g["avg"].get<double>(), 100 * g["settled"].get<double>());
    }
  }

  // 4. Object rotation: the same object turned about its frame's origin; the pose should turn
  // with it (SE(3) equivariance, paper supplementary "Robustness to Orientation Initialisations").
  {
    std::FILE* csv = std::fopen((out_dir / "rotation.csv").c_str(), "w");
    std::fprintf(csv, "object,angle_deg,hip_cm,root_orientation_deg,joint_mean_cm,plausible,body_penetration_cm\n");
    const int count = std::min<int>(rotation_objects, static_cast<int>(objects.size()));
    std::vector<double> joint_error;
    int plausible = 0, total = 0;
    std::fprintf(stderr, "object rotation: %d objects every %d degrees\n", count, rotation_step);
    ProgressBar bar(0, count);
    for (int o = 0; o < count; ++o) {
      const auto base = gps::SpdPoseJointPositions(full[o].result.pose);
      std::array<math::Quat, kCanonicalJointCount> base_local, base_world;
      std::array<Vec3, kCanonicalJointCount> base_p;
      gps::SpdPoseForwardKinematics(full[o].result.pose, base_local, base_world, base_p);
      for (int angle = 0; angle < 360; angle += rotation_step) {
        const math::Quat turn(Eigen::AngleAxisf(angle * math::kDegToRad, Vec3::UnitY()));
        const Vec3 pivot = objects[o].frame.origin;
        NamedSeat seat = objects[o].seat;
        for (Vec3& p : seat.mesh.positions) p = pivot + turn * (p - pivot);
        EvalObject turned;
        if (Status s = PrepareEvalObject(model, std::move(seat), objects[o].source, &turned); !s.ok()) return Fail(s);
        GoalSample g;
        // Judged against the turned mesh, facing the turned front.
        if (Status s = GoalPoseJudge::Create(turned.seat.mesh, turn * Vec3::UnitZ(), 0.0f, &turned.judge); !s.ok()) return Fail(s);
        if (Status s = SolveAndJudge(model, pairs_of(ablations[0]), turned, "sit", ablations[0].options, &energy, &g); !s.ok()) return Fail(s);
        std::array<math::Quat, kCanonicalJointCount> local, world;
        std::array<Vec3, kCanonicalJointCount> p;
        gps::SpdPoseForwardKinematics(g.result.pose, local, world, p);
        double sum = 0;
        for (int j = 0; j < kCanonicalJointCount; ++j) sum += (p[j] - (pivot + turn * (base[j] - pivot))).norm();
        const float hip = (p[kHips] - (pivot + turn * (base[kHips] - pivot))).norm();
        const float orientation = world[kHips].angularDistance(turn * base_world[kHips]);
        std::fprintf(csv, "%s,%d,%.2f,%.2f,%.2f,%d,%.3f\n", objects[o].seat.name.c_str(), angle, 100 * hip, orientation * math::kRadToDeg,
                     100 * sum / static_cast<double>(kCanonicalJointCount), g.plausible ? 1 : 0, 100 * g.metrics.body_penetration);
        joint_error.push_back(100 * sum / static_cast<double>(kCanonicalJointCount));
        plausible += g.plausible;
        ++total;
      }
      bar.Update(o, {});
    }
    bar.Finish();
    std::fclose(csv);
    summary["rotation"] = {{"objects", count},       {"step_deg", rotation_step},         {"solves", total}, {"plausible", plausible},
                           {"joint_mean_cm", Mean(joint_error)}, {"joint_max_cm", Quantile(joint_error, 1.0)}};
    std::printf("object rotation: %d solves, plausible %d, mean joint difference to the turned pose %.2f cm (max %.2f cm)\n", total,
                plausible, Mean(joint_error), Quantile(joint_error, 1.0));
  }

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(i ? argv[i] : "roam-eval");
  summary["run"] = {{"command", command}, {"seed", seed},           {"quick", quick},       {"objects", objects.size()},
                    {"procedural", procedural}, {"starts", starts}, {"threads", threads}, {"seconds", seconds}};
  std::ofstream(out_dir / "summary.json") << summary.dump(1) << "\n";
  std::printf("wrote %s (%.0f s)\n", (out_dir / "summary.json").c_str(), seconds);
  std::fflush(stdout);  // before the script's own output
  if (Flag(argc, argv, "--no-report")) return 0;
  // Debian's interpreter, which has python3-matplotlib (sdk/setup.sh), whatever PATH says.
  std::string report = std::string("/usr/bin/python3 ") + ROAM_EVAL_REPORT_SCRIPT + " '" + out_dir.string() + "'";
  if (const char* docs = Arg(argc, argv, "--publish")) report += std::string(" --publish '") + docs + "'";
  if (std::system(report.c_str()) != 0) return Fail(Status::Error(ROAM_ERROR_INTERNAL, "the report script failed: " + report));
  return 0;
}
