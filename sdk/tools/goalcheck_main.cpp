// roam-goalcheck: solves goal poses on seats with the runtime's solver and measures them
// (sdk/seats/goal_metrics.h): the figures of docs/gps.md "Report".
//   roam-goalcheck --bundle FILE.roam --seats DIR [--action sit|lie] [--random-transform SEED]
//                  [--out DIR] [--csv FILE]      (the 36 shared seats, or any OBJ folder)
//   roam-goalcheck --bundle FILE.roam --procedural N [--category chair|sofa2|...] [--seed S] ...
//   ... --animate N [--animate-csv FILE]   then the paper's Goal PE protocol (docs/animation.md §7):
//       from N starts 2-4 m away (in front, +-90 degrees around the seat's front, facing the seat
//       +-30 degrees) a character walks up and settles, 300 frames, with and without blending
//       (--animate-no-ik 1: foot-contact IK off, for the skating comparison)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "gps/goal_solver.h"
#include "io/gltf_animation_export.h"
#include "math/rotation.h"
#include "ndf/ndf_encoder.h"
#include "animation/approach_run.h"
#include "common/random.h"
#include "lnsm/lnsm_model.h"
#include "seats/goal_metrics.h"
#include "seats/seat_sets.h"

namespace {

using namespace roam;
using namespace roam::sdk;
namespace fs = std::filesystem;
using math::Vec3;

const char* Arg(int argc, char** argv, const char* name) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], name)) return argv[i + 1];
  }
  return nullptr;
}

int Fail(const Status& s) {
  std::fprintf(stderr, "roam-goalcheck: %s\n", s.message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* bundle_path = Arg(argc, argv, "--bundle");
  const char* seats_dir = Arg(argc, argv, "--seats");
  const char* procedural = Arg(argc, argv, "--procedural");
  if (bundle_path == nullptr || (seats_dir == nullptr && procedural == nullptr)) {
    std::fprintf(stderr, "usage: roam-goalcheck --bundle FILE.roam (--seats DIR | --procedural N [--category C] [--seed S])\n"
                         "       [--action sit|lie] [--random-transform SEED] [--yaw-starts K] [--out DIR] [--csv FILE]\n");
    return 2;
  }
  const std::string action = Arg(argc, argv, "--action") ? Arg(argc, argv, "--action") : "sit";
  const char* out_dir = Arg(argc, argv, "--out");
  const char* csv_path = Arg(argc, argv, "--csv");
  const uint64_t transform_seed = Arg(argc, argv, "--random-transform") ? std::stoull(Arg(argc, argv, "--random-transform")) : 0;

  ndf::NdfModel model;
  gps::GoalReferenceSet refs;
  if (Status s = gps::ReadGoalBundle(bundle_path, &model, &refs); !s.ok()) return Fail(s);
  std::vector<gps::PreparedReference> prepared(refs.references.size());
  gps::SpdQueryOptions query_options;
  if (const char* n = Arg(argc, argv, "--samples")) query_options.samples_per_group = std::stoi(n);
  for (size_t i = 0; i < prepared.size(); ++i) {
    if (Status s = gps::PrepareReference(model, refs.references[i], refs.limits, query_options, &prepared[i]); !s.ok()) return Fail(s);
  }
  // The pair of the seat's category, or with --any-pair every pair of the action.
  const bool any_pair = Arg(argc, argv, "--any-pair") != nullptr;
  auto pick = [&](const std::string& category) { return PickReferences(prepared, category, action == "lie" ? "lie" : "sit", any_pair); };

  std::vector<NamedSeat> seats;
  if (seats_dir != nullptr) {
    if (Status s = LoadSeatFolder(seats_dir, &seats); !s.ok()) return Fail(s);
  } else {
    const uint64_t first = Arg(argc, argv, "--seed") ? std::stoull(Arg(argc, argv, "--seed")) : 900000;
    const char* category = Arg(argc, argv, "--category");
    if (Status s = ProceduralSeats(std::stoi(procedural), first, category ? category : "", &seats); !s.ok()) return Fail(s);
  }

  gps::GoalOptions options = gps::DefaultGoalOptions();
  if (const char* k = Arg(argc, argv, "--yaw-starts")) options.yaw_starts = std::stoi(k);
  if (const char* k = Arg(argc, argv, "--screen")) options.screen_iterations = std::stoi(k);
  if (const char* k = Arg(argc, argv, "--threads")) options.threads = std::stoi(k);
  if (const char* k = Arg(argc, argv, "--finalists")) options.finalists = std::stoi(k);
  if (const char* k = Arg(argc, argv, "--stages")) options.schedule.stages.resize(std::stoi(k));
  if (const char* k = Arg(argc, argv, "--rotation-rate")) options.schedule.rotation_rate = std::stof(k);
  if (const char* k = Arg(argc, argv, "--root-iterations")) options.schedule.stages[0].iterations = std::stoi(k);
  if (const char* k = Arg(argc, argv, "--patience")) {
    for (auto& stage : options.schedule.stages) stage.patience = std::stoi(k);
  }
  if (const char* k = Arg(argc, argv, "--translation-rate")) options.schedule.translation_rate = std::stof(k);
  if (const char* k = Arg(argc, argv, "--late-translation")) {
    for (size_t i = 1; i < options.schedule.stages.size(); ++i) options.schedule.stages[i].translation_scale = std::stof(k);
  }
  if (const char* k = Arg(argc, argv, "--support")) {
    for (auto& stage : options.schedule.stages) stage.weights.support = std::stof(k);
  }
  if (const char* k = Arg(argc, argv, "--clearance")) {
    for (auto& stage : options.schedule.stages) stage.weights.clearance = std::stof(k);
  }
  // Tuning knobs (docs/gps.md "Weights"): λ per stage as "stage:floor:angle:prior" lists.
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--stage-weights") != 0) continue;
    int stage = 0;
    float f = 0, a = 0, r = 0;
    if (std::sscanf(argv[i + 1], "%d:%f:%f:%f", &stage, &f, &a, &r) == 4 && stage >= 0 && stage < static_cast<int>(options.schedule.stages.size())) {
      options.schedule.stages[stage].weights.floor = f;
      options.schedule.stages[stage].weights.angle_limits = a;
      options.schedule.stages[stage].weights.pose_prior = r;
    }
  }
  const int animate_starts = Arg(argc, argv, "--animate") ? std::stoi(Arg(argc, argv, "--animate")) : 0;
  lnsm::LnsmModel motion;
  if (animate_starts > 0) {
    if (Status s = lnsm::LoadLnsmModelFile(bundle_path, &motion); !s.ok()) return Fail(s);
  }
  std::FILE* animate_csv = Arg(argc, argv, "--animate-csv") ? std::fopen(Arg(argc, argv, "--animate-csv"), "w") : nullptr;
  if (animate_csv)
    std::fprintf(animate_csv, "seat,category,start,distance_m,azimuth_deg,facing_off_deg,blending,approach_frame,settled_frame,hip_pe_cm,hand_pe_cm,avg_pe_cm,final_hip_cm,skate_cm_s\n");
  struct PeSum {
    double hip = 0, hand = 0, avg = 0, skate = 0;
    int runs = 0, settled = 0;
  } pe[2];  // [0] without, [1] with blending
  gps::SpdEnergy energy;
  std::FILE* csv = csv_path ? std::fopen(csv_path, "w") : nullptr;
  if (csv) std::fprintf(csv, "seat,category,object_height_m,reference,hip_clearance_m,points_inside,max_penetration_m,lowest_foot_m,facing_cos,torso_up,body_penetration_m,plausible,energy,iterations,ms\n");
  std::printf("(%d thread%s per goal)\n", options.threads, options.threads == 1 ? "" : "s");
  std::printf("%-36s %-9s %-10s %7s %4s %6s %6s %6s %8s %5s %6s\n", "seat", "category", "reference", "hip_clr", "in", "pen", "foot",
              "facing", "energy", "iters", "ms");
  std::vector<double> times;
  if (out_dir) fs::create_directories(out_dir);
  for (size_t i = 0; i < seats.size(); ++i) {
    NamedSeat& seat = seats[i];
    // Optional random rigid motion (yaw about +Y, horizontal shift): the pose must follow it.
    Vec3 front = Vec3::UnitZ();
    if (transform_seed != 0) {
      Xoshiro256 rng(Xoshiro256::Derive(transform_seed, i));
      const float yaw = rng.Uniform(0.0f, 6.2831853f);
      const float dx = rng.Uniform(-2.0f, 2.0f);
      const float dz = rng.Uniform(-2.0f, 2.0f);
      const Eigen::AngleAxisf turn(yaw, Vec3::UnitY());
      for (Vec3& p : seat.mesh.positions) p = turn * p + Vec3(dx, 0.0f, dz);
      front = turn * front;
    }
    PointCloud cloud;
    if (Status s = SampleSeatCloud(seat, &cloud); !s.ok()) return Fail(s);
    const std::vector<const gps::PreparedReference*> candidates = pick(seat.category);
    if (candidates.empty()) return Fail(Status::Error(ROAM_ERROR_UNSUPPORTED, "no reference for action " + action));
    const auto start = std::chrono::steady_clock::now();
    ndf::ObjectLatent latent;
    gps::GoalResult result;
    Status s = ndf::EncodeCloud(model, cloud.points, &latent);
    if (s.ok()) s = gps::SolveGoalPose(model, candidates, latent, cloud.points, options, &energy, &result);
    const gps::PreparedReference* reference = candidates[s.ok() ? result.chosen_reference : 0];
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!s.ok()) return Fail(s);
    times.push_back(ms);
    std::unique_ptr<GoalPoseJudge> judge;
    if (Status js = GoalPoseJudge::Create(seat.mesh, front, 0.0f, &judge); !js.ok()) return Fail(js);
    const GoalPoseMetrics m = judge->Measure(result.pose);
    std::printf("%-36s %-9s %-10s %7.3f %4d %6.3f %6.3f %6.2f %8.2f %5d %6.0f\n", seat.name.c_str(), seat.category.c_str(),
                reference->source.name.c_str(), m.hip_clearance, m.points_inside, m.max_penetration, m.lowest_foot, m.facing_cos,
                result.energy, result.iterations, ms);
    if (Arg(argc, argv, "--verbose")) {
      std::unique_ptr<WindingNumberTree> tree;
      WindingNumberTree::Build(seat.mesh, 2.0f, &tree);
      const auto p = gps::SpdPoseJointPositions(result.pose);
      std::printf("   inside:");
      for (int j = 0; j < kCanonicalJointCount; ++j) {
        if (tree->WindingNumber(p[j]) > 0.5) std::printf(" %s", CanonicalSkeleton().joint_names[j].c_str());
      }
      std::printf("\n");
      gps::SeatRegion region;
      gps::BuildSeatRegion(cloud.points, &region);
      std::printf("   seat surface: snap height %.3f m above the floor, %d points, %.2f x %.2f m grid, deepest %.3f m, front %s (cos to the true front %.2f)\n",
                  region.snap.y() - region.floor,
                  region.points, region.columns * region.cell, region.rows * region.cell, region.deepest,
                  region.has_front ? "found" : "none", region.front.dot(front));
    }
    if (csv) {
      float low = std::numeric_limits<float>::infinity(), high = -low;  // the object's height: does it rise to a backrest?
      for (const Vec3& p : seat.mesh.positions) low = std::min(low, p.y()), high = std::max(high, p.y());
      std::fprintf(csv, "%s,%s,%.3f,%s,%.4f,%d,%.4f,%.4f,%.3f,%.3f,%.4f,%d,%.3f,%d,%.1f\n", seat.name.c_str(), seat.category.c_str(), high - low,
                   reference->source.name.c_str(), m.hip_clearance, m.points_inside, m.max_penetration, m.lowest_foot, m.facing_cos, m.torso_up, m.body_penetration,
                   IsPlausibleGoal(m, HasBackrest(seat.category, seat.mesh, 0.0f)) ? 1 : 0,
                   result.energy, result.iterations, ms);
    }
    const control::Goal goal = GoalFromPose(result.pose, action == "lie" ? lnsm::kLie : lnsm::kSit);
    for (int k = 0; k < animate_starts; ++k) {
      const ApproachStart from = DrawApproachStart(goal, front, Xoshiro256::Derive(NameSeed(seat.name), 1000 + k));
      ApproachOptions approach;
      approach.foot_ik = Arg(argc, argv, "--animate-no-ik") == nullptr;
      approach.start = from.position;
      approach.start_yaw = from.yaw;
      for (int blend = 1; blend >= 0; --blend) {
        approach.bidirectional_blending = blend == 1;
        ApproachResult r;
        if (Status as = RunApproach(motion, goal, cloud.points, approach, &r); !as.ok()) return Fail(as);
        PeSum& sum = pe[blend];
        sum.hip += r.hip_pe, sum.hand += r.hand_pe, sum.avg += r.avg_pe, sum.skate += r.MeanSkate();
        ++sum.runs;
        sum.settled += r.settled_frame >= 0;
        if (animate_csv)
          std::fprintf(animate_csv, "%s,%s,%d,%.2f,%.1f,%.1f,%d,%d,%d,%.2f,%.2f,%.2f,%.2f,%.2f\n", seat.name.c_str(), seat.category.c_str(), k,
                       from.distance, from.azimuth_deg, from.facing_off_deg, blend, r.approach_frame, r.settled_frame, 100 * r.hip_pe, 100 * r.hand_pe, 100 * r.avg_pe,
                       100 * r.final_hip_error, 100 * r.MeanSkate());
      }
    }
    if (out_dir) {
      const Clip still = gps::SpdPoseClip(result.pose);
      GltfExportOptions gltf;
      gltf.scene_mesh = &seat.mesh;
      if (Status es = ExportGltfAnimation(still, gltf, (fs::path(out_dir) / (seat.name + ".glb")).string()); !es.ok()) return Fail(es);
    }
  }
  if (csv) std::fclose(csv);
  if (animate_csv) std::fclose(animate_csv);
  for (int blend = 1; blend >= 0 && animate_starts > 0; --blend) {
    const PeSum& s = pe[blend];
    std::printf("Goal PE %s blending over %d runs: hip %.2f cm, hand %.2f cm, avg %.2f cm; settled in %d; foot skate %.1f cm/s\n",
                blend ? "with" : "without", s.runs, 100 * s.hip / s.runs, 100 * s.hand / s.runs, 100 * s.avg / s.runs, s.settled,
                100 * s.skate / s.runs);
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    std::printf("time per goal pose (encode + solve): median %.0f ms, p90 %.0f ms over %zu seats\n", times[times.size() / 2],
                times[std::min(times.size() - 1, times.size() * 9 / 10)], times.size());
  }
  return 0;
}
