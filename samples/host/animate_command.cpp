// roam_host animate: a character walks up to a seat and sits (or lies) on it, through the
// public C ABI only: object -> goal pose -> character -> roam_step at 30 Hz.
//   roam_host animate --object FILE [--action sit|lie] [--start X,Z] [--start-yaw DEG]
//                     [--frames N] [--seed N] [--bundle FILE] --out anim.json [--gltf FILE]
// Defaults: start 3 m in front of the object (+Z, objects face +Z), facing it; 300 frames.
// anim.json (a stable schema; docs/animation.md §6):
//   {"fps": 30, "goal": {<pose.json of roam_host goal>}, "joint_names": [...],
//    "frames": [{"joints": [[x, y, z], ...]}, ...], "events": [{"frame": F, "type": "seated"}, ...]}
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "host_common.h"

namespace {

struct Event {
  uint64_t frame;
  roam_character_event_type type;
};

const char* EventName(roam_character_event_type type) {
  switch (type) {
    case ROAM_EVENT_REACHED_APPROACH: return "reached_approach";
    case ROAM_EVENT_SEATED: return "seated";
    case ROAM_EVENT_LYING: return "lying";
    case ROAM_EVENT_STOOD_UP: return "stood_up";
  }
  return "unknown";
}

void OnEvent(roam_character, roam_character_event_type type, uint64_t frame, void* user_data) {
  static_cast<std::vector<Event>*>(user_data)->push_back({frame, type});
}

struct Recording {
  std::vector<float> positions;  // frame-major, joint * 3
  std::vector<float> rotations;  // frame-major, joint * 4 (local)
  std::vector<float> roots;      // frame * 3
};

bool WriteAnimJson(const char* path, const roam_skeleton_info& skeleton, const roam_goal_result& goal, const Recording& rec,
                   const std::vector<Event>& events) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f, "{\"fps\": %.1f,\n\"goal\": ", ROAM_RUNTIME_FPS);
  WritePoseObject(f, skeleton, goal);
  std::fprintf(f, ",\n\"joint_names\": [");
  for (uint32_t j = 0; j < skeleton.joint_count; ++j) std::fprintf(f, j ? ", \"%s\"" : "\"%s\"", skeleton.names[j]);
  std::fprintf(f, "],\n\"frames\": [\n");
  const size_t joints = skeleton.joint_count, frames = rec.roots.size() / 3;
  for (size_t t = 0; t < frames; ++t) {
    std::fprintf(f, "{\"joints\": [");
    for (size_t j = 0; j < joints; ++j) {
      const float* p = &rec.positions[(t * joints + j) * 3];
      std::fprintf(f, j ? ", [%.4f, %.4f, %.4f]" : "[%.4f, %.4f, %.4f]", p[0], p[1], p[2]);
    }
    std::fprintf(f, "]}%s\n", t + 1 < frames ? "," : "");
  }
  std::fprintf(f, "],\n\"events\": [");
  for (size_t i = 0; i < events.size(); ++i)
    std::fprintf(f, "%s{\"frame\": %llu, \"type\": \"%s\"}", i ? ", " : "", static_cast<unsigned long long>(events[i].frame),
                 EventName(events[i].type));
  std::fprintf(f, "]}\n");
  return std::fclose(f) == 0;
}

int Usage() {
  std::fprintf(stderr,
               "usage: roam_host animate --object FILE(.obj|.gltf|.glb) --out anim.json [--gltf FILE] [--action sit|lie]\n"
               "                         [--start X,Z] [--start-yaw DEG] [--frames N] [--seed N] [--bundle FILE.roam]\n");
  return 2;
}

}  // namespace

int Animate(const Args& args) {
  const char* object_path = args.Get("--object");
  const char* out = args.Get("--out");
  if (!object_path || !out) return Usage();
  const std::string action = args.Get("--action") ? args.Get("--action") : "sit";
  if (action != "sit" && action != "lie") return Usage();
  float start[3] = {0.0f, 0.0f, 3.0f};
  if (const char* s = args.Get("--start")) {
    if (std::sscanf(s, "%f,%f", &start[0], &start[2]) != 2) return Usage();
  }
  // Default facing: toward the object's origin.
  float yaw = std::atan2(-start[0], -start[2]);
  if (const char* y = args.Get("--start-yaw")) yaw = static_cast<float>(std::atof(y) * 3.14159265358979 / 180.0);
  const int frames = args.Get("--frames") ? std::atoi(args.Get("--frames")) : 300;
  if (frames < 1 || frames > 100000) return Usage();
  const char* bundle = args.Get("--bundle") ? args.Get("--bundle") : kDefaultBundlePath;

  roam_context* ctx = CreateContext(bundle, 1);
  int status = 1;
  roam_skeleton_info skeleton = roam_skeleton_info_default();
  roam_object_desc object_desc = roam_object_desc_default();
  object_desc.mesh_path = object_path;
  roam_object object{};
  roam_goal_desc goal_desc = roam_goal_desc_default();
  goal_desc.action = action == "lie" ? ROAM_ACTION_LIE : ROAM_ACTION_SIT;
  if (const char* seed = args.Get("--seed")) goal_desc.seed = static_cast<uint32_t>(std::strtoul(seed, nullptr, 10));
  roam_goal_ticket ticket{};
  roam_goal_result goal = roam_goal_result_default();
  std::vector<Event> events;
  if (roam_get_skeleton(ctx, &skeleton) == ROAM_OK && roam_object_create(ctx, &object_desc, &object) == ROAM_OK) {
    goal_desc.object = object;
    if (roam_goal_submit(ctx, &goal_desc, &ticket) == ROAM_OK && roam_goal_wait(ctx, ticket, 600000, &goal) == ROAM_OK) {
      std::printf("%s: %s goal (reference %s) in %.0f ms\n", object_path, action.c_str(), goal.reference_name, goal.milliseconds);
      roam_character_desc desc = roam_character_desc_default();
      desc.position[0] = start[0], desc.position[2] = start[2];
      desc.yaw = yaw;
      desc.event_callback = OnEvent;
      desc.user_data = &events;
      roam_character character{};
      roam_interact_desc interact = roam_interact_desc_default();
      interact.goal = &goal;
      interact.object = object;
      if (roam_character_create(ctx, &desc, &character) == ROAM_OK && roam_character_interact(ctx, character, &interact) == ROAM_OK) {
        Recording rec;
        std::vector<float> positions(ROAM_CANONICAL_JOINT_COUNT * 3), rotations(ROAM_CANONICAL_JOINT_COUNT * 4);
        roam_pose pose = roam_pose_default();
        pose.joint_capacity = ROAM_CANONICAL_JOINT_COUNT;
        pose.model_positions = positions.data();
        pose.local_rotations = rotations.data();
        bool ok = true;
        for (int f = 0; f < frames && ok; ++f) {
          ok = roam_step(ctx, 1.0f / ROAM_RUNTIME_FPS) == ROAM_OK && roam_character_get_pose(ctx, character, &pose) == ROAM_OK;
          rec.positions.insert(rec.positions.end(), positions.begin(), positions.end());
          rec.rotations.insert(rec.rotations.end(), rotations.begin(), rotations.end());
          rec.roots.insert(rec.roots.end(), pose.root_translation, pose.root_translation + 3);
        }
        const float* hips = pose.root_translation;
        const float error = std::sqrt(std::pow(hips[0] - goal.world_positions[0][0], 2.0f) + std::pow(hips[1] - goal.world_positions[0][1], 2.0f) +
                                      std::pow(hips[2] - goal.world_positions[0][2], 2.0f));
        for (const Event& e : events) std::printf("  frame %4llu: %s\n", static_cast<unsigned long long>(e.frame), EventName(e.type));
        std::printf("  after %d frames: hips %.3f m from the goal's\n", frames, error);
        status = ok && WriteAnimJson(out, skeleton, goal, rec, events) ? 0 : 1;
        if (status == 0) std::printf("wrote %s\n", out);
        if (const char* gltf_path = args.Get("--gltf"); gltf_path && status == 0) {
          roam_clip_frames_desc clip_desc = roam_clip_frames_desc_default();
          clip_desc.frame_count = static_cast<uint32_t>(rec.roots.size() / 3);
          clip_desc.fps = ROAM_RUNTIME_FPS;
          clip_desc.root_translations = rec.roots.data();
          clip_desc.local_rotations = rec.rotations.data();
          roam_clip clip{};
          roam_export_desc gltf = roam_export_desc_default();
          gltf.path = gltf_path;
          status = roam_clip_create(ctx, &clip_desc, &clip) == ROAM_OK && roam_clip_export(ctx, clip, &gltf) == ROAM_OK ? 0 : 1;
          if (status == 0) std::printf("wrote %s\n", gltf_path);
        }
      }
    } else if (goal.message[0] != '\0') {
      std::fprintf(stderr, "roam_host animate: goal failed: %s\n", goal.message);
    }
  }
  if (status != 0 && roam_context_last_error(ctx)[0] != '\0') std::fprintf(stderr, "roam_host animate: %s\n", roam_context_last_error(ctx));
  roam_context_destroy(ctx);
  return status;
}
