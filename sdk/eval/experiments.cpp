#include "eval/experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "animation/approach_run.h"
#include "common/random.h"
#include "console/progress.h"
#include "eval/success_curve.h"
#include "math/rotation.h"

namespace roam::sdk {
namespace {

using math::Vec3;
using nlohmann::json;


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

// A CSV file that closes itself on every return path.
using CsvFile = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
Status OpenCsv(const std::filesystem::path& path, const char* header, CsvFile* out) {
  out->reset(std::fopen(path.c_str(), "w"));
  if (!*out) return Status::Error(ROAM_ERROR_IO, "cannot write " + path.string());
  std::fputs(header, out->get());
  return Status::Ok();
}

}  // namespace

Status RunAblations(EvalRun& run, std::vector<Ablation>& ablations, const PairsOf& pairs_of, std::vector<std::vector<GoalSample>>* out) {
  std::vector<std::vector<GoalSample>>& samples = *out;
  samples.assign(ablations.size(), std::vector<GoalSample>(run.objects.size()));
  CsvFile poses(nullptr, &std::fclose);
  ROAM_RETURN_IF_ERROR(OpenCsv(run.out / "poses.csv",
                               "ablation,object,category,source,reference,plausible,body_penetration_cm,points_inside,max_penetration_cm,"
                               "hip_clearance_cm,lowest_foot_cm,facing_cos,torso_up,drift_mean_cm,drift_max_cm,energy,iterations,solve_ms\n",
                               &poses));
  for (size_t a = 0; a < ablations.size(); ++a) {
    Ablation& ablation = ablations[a];
    ablation.options.threads = run.threads;
    std::fprintf(stderr, "ablation %zu/%zu: %s\n", a + 1, ablations.size(), ablation.name.c_str());
    ProgressBar bar(0, static_cast<int64_t>(run.objects.size()));
    std::vector<float> penetration, drift;
    std::vector<double> ms;
    int plausible = 0;
    for (size_t o = 0; o < run.objects.size(); ++o) {
      GoalSample& g = samples[a][o];
      if (Status s = SolveAndJudge(*run.model, pairs_of(ablation), run.objects[o], "sit", ablation.options, &run.energy, &g); !s.ok()) return s;
      const GoalPoseMetrics& m = g.metrics;
      std::fprintf(poses.get(), "%s,%s,%s,%s,%s,%d,%.3f,%d,%.3f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.4f,%d,%.1f\n", ablation.name.c_str(),
                   run.objects[o].seat.name.c_str(), run.objects[o].seat.category.c_str(), run.objects[o].source.c_str(), g.reference->source.name.c_str(),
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
    run.summary["ablations"].push_back({{"name", ablation.name},
                                        {"description", ablation.description},
                                        {"objects", run.objects.size()},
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
                ablation.name.c_str(), plausible, run.objects.size(), pen.area, 100 * Quantile(pen_d, 0.5), stable.area,
                100 * Quantile(drift_d, 0.5), Quantile(ms, 0.5));
  }
  run.summary["curves"] = {{"penetration_max_cm", 100 * kPenetrationRange}, {"drift_max_cm", 100 * kDriftRange}, {"steps", kCurveSteps}};
  return Status::Ok();
}

Status RunShapeChange(EvalRun& run, const std::vector<GoalSample>& full) {
  CsvFile file(nullptr, &std::fclose);
  ROAM_RETURN_IF_ERROR(OpenCsv(run.out / "shape_change.csv",
                               "object,category,source,backrest,reference,chamfer_cm,root_translation_cm,root_orientation_deg,joint_position_cm\n", &file));
  std::FILE* csv = file.get();
  std::map<const gps::PreparedReference*, std::pair<ObjectFrame, std::vector<Vec3>>> reference_side;
  std::vector<double> chamfer, translation, orientation, joints;
  for (size_t o = 0; o < run.objects.size(); ++o) {
    const gps::PreparedReference* r = full[o].reference;
    auto it = reference_side.find(r);
    if (it == reference_side.end()) {
      ObjectFrame frame;
      if (Status s = ObjectFrameOf(r->source.cloud, &frame); !s.ok()) return s;
      it = reference_side.emplace(r, std::make_pair(frame, LocalCloud(r->source.cloud, frame))).first;
    }
    float d = 0.0f;
    if (Status s = ChamferDistance(LocalCloud(run.objects[o].cloud.points, run.objects[o].frame), it->second.second, &d); !s.ok()) return s;
    const PoseChange c = MeasurePoseChange(full[o].result.pose, run.objects[o].frame, r->source.pose, it->second.first);
    const EvalObject& object = run.objects[o];
    std::fprintf(csv, "%s,%s,%s,%d,%s,%.2f,%.2f,%.2f,%.2f\n", object.seat.name.c_str(), object.seat.category.c_str(), object.source.c_str(),
                 object.has_backrest ? 1 : 0, r->source.name.c_str(), 100 * d, 100 * c.root_translation, c.root_orientation * math::kRadToDeg, 100 * c.joint_position);
    chamfer.push_back(d), translation.push_back(c.root_translation), orientation.push_back(c.root_orientation), joints.push_back(c.joint_position);
  }
  run.summary["shape_change"] = {{"pearson_root_translation", Pearson(chamfer, translation)},
                                 {"pearson_root_orientation", Pearson(chamfer, orientation)},
                                 {"pearson_joint_position", Pearson(chamfer, joints)},
                                 {"chamfer_median_cm", 100 * Quantile(chamfer, 0.5)},
                                 {"root_translation_median_cm", 100 * Quantile(translation, 0.5)},
                                 {"root_orientation_median_deg", Quantile(orientation, 0.5) * math::kRadToDeg},
                                 {"joint_position_median_cm", 100 * Quantile(joints, 0.5)}};
  return Status::Ok();
}

Status RunGoalPe(EvalRun& run, const std::vector<GoalSample>& full, int starts) {
  CsvFile file(nullptr, &std::fclose);
  ROAM_RETURN_IF_ERROR(OpenCsv(run.out / "goal_pe.csv",
                               "object,category,source,start,distance_m,azimuth_deg,facing_off_deg,blending,approach_frame,settled_frame,"
                               "hip_pe_cm,hand_pe_cm,avg_pe_cm,skate_cm_s\n",
                               &file));
  std::FILE* csv = file.get();
  std::fprintf(stderr, "Goal PE: %zu objects x %d starts, with and without blending\n", run.objects.size(), starts);
  ProgressBar bar(0, static_cast<int64_t>(run.objects.size()));
  std::map<std::string, std::vector<double>> pe;  // "<source>/<blend>/<hip|hand|avg|settled|skate>"
  for (size_t o = 0; o < run.objects.size(); ++o) {
    const control::Goal goal = GoalFromPose(full[o].result.pose, lnsm::kSit);
    for (int k = 0; k < starts; ++k) {
      const ApproachStart from = DrawApproachStart(goal, Vec3::UnitZ(), Xoshiro256::Derive(run.seed, NameSeed(run.objects[o].seat.name) + k));
      for (int blend = 1; blend >= 0; --blend) {
        ApproachOptions options;
        options.start = from.position;
        options.start_yaw = from.yaw;
        options.bidirectional_blending = blend == 1;
        ApproachResult r;
        if (Status s = RunApproach(*run.motion, goal, run.objects[o].cloud.points, options, &r); !s.ok()) return s;
        std::fprintf(csv, "%s,%s,%s,%d,%.2f,%.1f,%.1f,%d,%d,%d,%.2f,%.2f,%.2f,%.2f\n", run.objects[o].seat.name.c_str(),
                     run.objects[o].seat.category.c_str(), run.objects[o].source.c_str(), k, from.distance, from.azimuth_deg, from.facing_off_deg,
                     blend, r.approach_frame, r.settled_frame, 100 * r.hip_pe, 100 * r.hand_pe, 100 * r.avg_pe, 100 * r.MeanSkate());
        for (const std::string& source : {run.objects[o].source, std::string("all")}) {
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
  for (const auto& [key, values] : pe) {
    const size_t a = key.find('/'), b = key.rfind('/');
    run.summary["goal_pe"][key.substr(0, a)][key.substr(a + 1, b - a - 1)][key.substr(b + 1)] = Mean(values);
    run.summary["goal_pe"][key.substr(0, a)][key.substr(a + 1, b - a - 1)]["runs"] = values.size();
  }
  for (const char* blend : {"blending", "no_blending"}) {
    const json& g = run.summary["goal_pe"]["all"][blend];
    std::printf("Goal PE %-11s over %d runs: hip %.2f cm, hand %.2f cm, avg %.2f cm, settled %.0f%%\n", blend, g["runs"].get<int>(),
                g["hip"].get<double>(), g["hand"].get<double>(), g["avg"].get<double>(), 100 * g["settled"].get<double>());
  }
  return Status::Ok();
}

Status RunRotation(EvalRun& run, const std::vector<GoalSample>& full, const Ablation& full_setting, std::span<const gps::PreparedReference> pairs,
                   int objects, int step) {
  CsvFile file(nullptr, &std::fclose);
  ROAM_RETURN_IF_ERROR(
      OpenCsv(run.out / "rotation.csv", "object,angle_deg,hip_cm,root_orientation_deg,joint_mean_cm,plausible,body_penetration_cm\n", &file));
  std::FILE* csv = file.get();
  const int count = std::min<int>(objects, static_cast<int>(run.objects.size()));
  std::vector<double> joint_error;
  int plausible = 0, total = 0;
  std::fprintf(stderr, "object rotation: %d objects every %d degrees\n", count, step);
  ProgressBar bar(0, count);
  for (int o = 0; o < count; ++o) {
    std::array<math::Quat, kCanonicalJointCount> base_local, base_world;
    std::array<Vec3, kCanonicalJointCount> base;
    gps::SpdPoseForwardKinematics(full[o].result.pose, base_local, base_world, base);
    for (int angle = 0; angle < 360; angle += step) {
      const math::Quat turn(Eigen::AngleAxisf(angle * math::kDegToRad, Vec3::UnitY()));
      const Vec3 pivot = run.objects[o].frame.origin;
      NamedSeat seat = run.objects[o].seat;
      for (Vec3& p : seat.mesh.positions) p = pivot + turn * (p - pivot);
      EvalObject turned;
      // Judged against the turned mesh, facing the turned front.
      if (Status s = PrepareEvalObject(*run.model, std::move(seat), run.objects[o].source, turn * Vec3::UnitZ(), &turned); !s.ok()) return s;
      GoalSample g;
      if (Status s = SolveAndJudge(*run.model, pairs, turned, "sit", full_setting.options, &run.energy, &g); !s.ok()) return s;
      std::array<math::Quat, kCanonicalJointCount> local, world;
      std::array<Vec3, kCanonicalJointCount> p;
      gps::SpdPoseForwardKinematics(g.result.pose, local, world, p);
      double sum = 0;
      for (int j = 0; j < kCanonicalJointCount; ++j) sum += (p[j] - (pivot + turn * (base[j] - pivot))).norm();
      const float hip = (p[kHips] - (pivot + turn * (base[kHips] - pivot))).norm();
      const float orientation = world[kHips].angularDistance(turn * base_world[kHips]);
      std::fprintf(csv, "%s,%d,%.2f,%.2f,%.2f,%d,%.3f\n", run.objects[o].seat.name.c_str(), angle, 100 * hip, orientation * math::kRadToDeg,
                   100 * sum / static_cast<double>(kCanonicalJointCount), g.plausible ? 1 : 0, 100 * g.metrics.body_penetration);
      joint_error.push_back(100 * sum / static_cast<double>(kCanonicalJointCount));
      plausible += g.plausible;
      ++total;
    }
    bar.Update(o, {});
  }
  bar.Finish();
  run.summary["rotation"] = {{"objects", count},       {"step_deg", step},         {"solves", total}, {"plausible", plausible},
                             {"joint_mean_cm", Mean(joint_error)}, {"joint_max_cm", Quantile(joint_error, 1.0)}};
  std::printf("object rotation: %d solves, plausible %d, mean joint difference to the turned pose %.2f cm (max %.2f cm)\n", total,
              plausible, Mean(joint_error), Quantile(joint_error, 1.0));
  return Status::Ok();
}

}  // namespace roam::sdk
