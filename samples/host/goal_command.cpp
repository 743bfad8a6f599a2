// roam_host goal: a goal pose on one seat, through the public C ABI only.
//   roam_host goal --object FILE(.obj|.gltf|.glb) [--action sit|lie] [--category chair|sofa|stool]
//                  [--yaw DEG] [--translate X,Y,Z] [--seed N] [--threads N] [--bundle FILE]
//                  --out pose.json [--gltf FILE]
// The object is turned by --yaw about +Y, then moved by --translate; the pose comes back in
// that world frame. pose.json (a stable schema, other tools read it; docs/gps.md):
//   {"action": "sit", "reference": "sit_chair",
//    "joints": [{"name": "Hips", "parent": null, "position": [x, y, z], "rotation": [x, y, z, w]}, ...],
//    "root": {"translation": [x, y, z], "rotation": [x, y, z, w]},
//    "energy": E, "stage_energy": [...], "iterations": N, "milliseconds": T}
// positions in metres, rotations world-space unit quaternions (x, y, z, w).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "host_common.h"

void WritePoseObject(std::FILE* f, const roam_skeleton_info& skeleton, const roam_goal_result& r) {
  std::fprintf(f, "{\n  \"action\": \"%s\",\n  \"reference\": \"%s\",\n  \"joints\": [\n", r.action == ROAM_ACTION_LIE ? "lie" : "sit",
               r.reference_name);
  for (uint32_t j = 0; j < r.joint_count; ++j) {
    const int parent = skeleton.parents[j];
    std::fprintf(f, "    {\"name\": \"%s\", \"parent\": ", skeleton.names[j]);
    if (parent < 0) std::fprintf(f, "null");
    else std::fprintf(f, "\"%s\"", skeleton.names[parent]);
    std::fprintf(f, ", \"position\": ");
    WriteFloats(f, r.world_positions[j], 3);
    std::fprintf(f, ", \"rotation\": ");
    WriteFloats(f, r.world_rotations[j], 4);
    std::fprintf(f, "}%s\n", j + 1 < r.joint_count ? "," : "");
  }
  std::fprintf(f, "  ],\n  \"root\": {\"translation\": ");
  WriteFloats(f, r.root_translation, 3);
  std::fprintf(f, ", \"rotation\": ");
  WriteFloats(f, r.world_rotations[0], 4);
  std::fprintf(f, "},\n  \"energy\": %.6f,\n  \"stage_energy\": ", r.energy);
  WriteFloats(f, r.stage_energy, static_cast<int>(r.stage_count));
  std::fprintf(f, ",\n  \"iterations\": %u,\n  \"milliseconds\": %.3f\n}", r.iterations, r.milliseconds);
}

bool ParseVec3(const char* text, float out[3]) {
  return text != nullptr && std::sscanf(text, "%f,%f,%f", &out[0], &out[1], &out[2]) == 3;
}

void WriteFloats(std::FILE* f, const float* v, int n) {
  std::fputc('[', f);
  for (int i = 0; i < n; ++i) std::fprintf(f, i ? ", %.6f" : "%.6f", v[i]);
  std::fputc(']', f);
}

namespace {

bool WritePoseJson(const char* path, const roam_skeleton_info& skeleton, const roam_goal_result& r) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  WritePoseObject(f, skeleton, r);
  std::fputc('\n', f);
  return std::fclose(f) == 0;
}

int Usage() {
  std::fprintf(stderr,
               "usage: roam_host goal --object FILE(.obj|.gltf|.glb) --out pose.json [--gltf FILE] [--action sit|lie]\n"
               "                      [--category chair|sofa|stool] [--yaw DEG] [--translate X,Y,Z] [--seed N] [--threads N]\n"
               "                      [--bundle FILE.roam]\n");
  return 2;
}

}  // namespace

int Goal(const Args& args) {
  const char* object_path = args.Get("--object");
  const char* out = args.Get("--out");
  if (!object_path || !out) return Usage();
  roam_goal_desc goal = roam_goal_desc_default();
  const std::string action = args.Get("--action") ? args.Get("--action") : "sit";
  if (action != "sit" && action != "lie") return Usage();
  goal.action = action == "lie" ? ROAM_ACTION_LIE : ROAM_ACTION_SIT;
  if (const char* c = args.Get("--category")) {
    if (std::strcmp(c, "chair") == 0) goal.category = ROAM_SEAT_CHAIR;
    else if (std::strcmp(c, "sofa") == 0) goal.category = ROAM_SEAT_SOFA;
    else if (std::strcmp(c, "stool") == 0) goal.category = ROAM_SEAT_STOOL;
    else return Usage();
  }
  roam_object_desc object_desc = roam_object_desc_default();
  object_desc.mesh_path = object_path;
  if (const char* yaw = args.Get("--yaw")) object_desc.yaw = static_cast<float>(std::atof(yaw) * 3.14159265358979 / 180.0);
  if (args.Get("--translate") && !ParseVec3(args.Get("--translate"), object_desc.translation)) return Usage();
  if (const char* seed = args.Get("--seed")) goal.seed = static_cast<uint32_t>(std::strtoul(seed, nullptr, 10));
  const uint32_t threads = args.Get("--threads") ? static_cast<uint32_t>(std::atoi(args.Get("--threads"))) : 1;
  goal.threads = threads;
  const char* bundle = args.Get("--bundle") ? args.Get("--bundle") : kDefaultBundlePath;

  roam_context* ctx = CreateContext(bundle, 1);  // one request: one worker, `threads` inside it
  int status = 1;
  roam_object object{};
  roam_goal_ticket ticket{};
  roam_goal_result result = roam_goal_result_default();
  roam_skeleton_info skeleton = roam_skeleton_info_default();
  if (roam_object_create(ctx, &object_desc, &object) == ROAM_OK && roam_get_skeleton(ctx, &skeleton) == ROAM_OK) {
    goal.object = object;
    if (roam_goal_submit(ctx, &goal, &ticket) == ROAM_OK) {
      const roam_result r = roam_goal_wait(ctx, ticket, 600000, &result);
      if (r == ROAM_OK) {
        std::printf("%s: %s pose (reference %s), energy %.3f, %u iterations, %.0f ms; hips at (%.3f, %.3f, %.3f)\n", object_path,
                    action.c_str(), result.reference_name, result.energy, result.iterations, result.milliseconds,
                    result.root_translation[0], result.root_translation[1], result.root_translation[2]);
        status = WritePoseJson(out, skeleton, result) ? 0 : 1;
        if (status == 0) std::printf("wrote %s\n", out);
        else std::fprintf(stderr, "roam_host goal: cannot write %s\n", out);
        if (const char* gltf_path = args.Get("--gltf"); gltf_path && status == 0) {
          roam_export_desc gltf = roam_export_desc_default();
          gltf.path = gltf_path;
          status = roam_goal_export(ctx, &result, object, &gltf) == ROAM_OK ? 0 : 1;
          if (status == 0) std::printf("wrote %s\n", gltf_path);
        }
      } else if (r == ROAM_TIMEOUT) {
        std::fprintf(stderr, "roam_host goal: no result within 10 minutes\n");
      } else {
        std::fprintf(stderr, "roam_host goal: %s (%s)\n", roam_result_string(r), result.message);
      }
      roam_goal_release(ctx, ticket);
    }
  }
  if (status != 0 && roam_context_last_error(ctx)[0] != '\0') std::fprintf(stderr, "roam_host goal: %s\n", roam_context_last_error(ctx));
  roam_context_destroy(ctx);
  return status;
}
