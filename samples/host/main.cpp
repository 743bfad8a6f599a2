// roam_host: the sample host. It uses nothing but the public C ABI (plugin_api/roam.h),
// exactly as a game engine would.
//   roam_host info
//   roam_host retarget --input CLIP(.bvh | .amc --asf FILE) --out FILE.gltf [--bvh FILE.bvh] [--fps N]
//   roam_host goal --object FILE --out pose.json [...]   (goal_command.cpp)
//   roam_host animate --object FILE --out anim.json [...] (animate_command.cpp)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "host_common.h"
#include "roam.h"

namespace {

void PrintLog(roam_log_level level, roam_log_item, const char* message, void*) {
  if (level <= ROAM_LOG_WARNING) std::fprintf(stderr, "[roam] %s\n", message);
}

}  // namespace

// Creates a context whose errors are printed; exits on failure (a sample may be blunt).
roam_context* CreateContext(const char* bundle_path, uint32_t worker_threads) {
  roam_context_desc desc = roam_context_desc_default();
  desc.logger.func = PrintLog;
  desc.bundle_path = bundle_path;
  desc.worker_threads = worker_threads;
  roam_context* ctx = nullptr;
  if (roam_result r = roam_context_create(&desc, &ctx); r != ROAM_OK) {
    std::fprintf(stderr, "roam_context_create failed: %s\n", roam_result_string(r));
    std::exit(1);
  }
  return ctx;
}

namespace {

bool ParseArgs(int argc, char** argv, int first, Args* out) {
  for (int i = first; i < argc; i += 2) {
    if (std::strncmp(argv[i], "--", 2) != 0 || i + 1 >= argc) {
      std::fprintf(stderr, "expected --name value, got '%s'\n", argv[i]);
      return false;
    }
    out->values.emplace_back(argv[i], argv[i + 1]);
  }
  return true;
}

int Info() {
  const uint32_t lib = roam_get_version();
  std::printf("ROAM SDK\n  library version %u.%u.%u, header ABI %u.%u.%u\n", ROAM_VERSION_MAJOR(lib), ROAM_VERSION_MINOR(lib),
              ROAM_VERSION_PATCH(lib), ROAM_VERSION_MAJOR(ROAM_ABI_VERSION), ROAM_VERSION_MINOR(ROAM_ABI_VERSION),
              ROAM_VERSION_PATCH(ROAM_ABI_VERSION));
  std::printf("  runtime frame rate %.0f fps\n", ROAM_RUNTIME_FPS);
  roam_context* ctx = CreateContext(nullptr, 0);
  roam_skeleton_info skeleton = roam_skeleton_info_default();
  if (roam_get_skeleton(ctx, &skeleton) != ROAM_OK) {
    std::fprintf(stderr, "%s\n", roam_context_last_error(ctx));
    roam_context_destroy(ctx);
    return 1;
  }
  std::printf("  canonical skeleton: %u joints\n", skeleton.joint_count);
  for (uint32_t j = 0; j < skeleton.joint_count; ++j) {
    const int p = skeleton.parents[j];
    std::printf("    %2u %-14s parent %-14s offset (%6.3f %6.3f %6.3f)\n", j, skeleton.names[j], p < 0 ? "-" : skeleton.names[p],
                skeleton.rest_offsets[j][0], skeleton.rest_offsets[j][1], skeleton.rest_offsets[j][2]);
  }
  std::printf("  default model bundle: %s\n", kDefaultBundlePath);
  roam_context_destroy(ctx);
  return 0;
}

int Retarget(const Args& args) {
  const char* input = args.Get("--input");
  const char* out = args.Get("--out");
  if (!input || !out) {
    std::fprintf(stderr, "usage: roam_host retarget --input CLIP(.bvh|.amc --asf FILE) --out FILE.gltf [--bvh FILE.bvh] [--fps N]\n");
    return 2;
  }
  roam_context* ctx = CreateContext(nullptr, 0);
  roam_clip_desc desc = roam_clip_desc_default();
  desc.path = input;
  desc.asf_path = args.Get("--asf");
  if (const char* fps = args.Get("--fps")) desc.target_fps = static_cast<float>(std::atof(fps));
  roam_clip clip{};
  int status = 1;
  if (roam_clip_load(ctx, &desc, &clip) == ROAM_OK) {
    roam_clip_info info = roam_clip_info_default();
    roam_clip_get_info(ctx, clip, &info);
    std::printf("%s: %u frames at %.0f fps (%.2f s), from %u source joints at %.0f fps, scale %.4f, %u joints mapped\n", input,
                info.frame_count, info.fps, info.duration_seconds, info.source_joint_count, info.source_fps, info.source_scale,
                info.mapped_joint_count);
    roam_export_desc gltf = roam_export_desc_default();
    gltf.path = out;
    status = roam_clip_export(ctx, clip, &gltf) == ROAM_OK ? 0 : 1;
    if (status == 0) std::printf("wrote %s\n", out);
    if (const char* bvh_path = args.Get("--bvh"); bvh_path && status == 0) {
      roam_export_desc bvh = roam_export_desc_default();
      bvh.path = bvh_path;
      status = roam_clip_export(ctx, clip, &bvh) == ROAM_OK ? 0 : 1;
      if (status == 0) std::printf("wrote %s\n", bvh_path);
    }
    roam_clip_destroy(ctx, clip);
  }
  if (status != 0) std::fprintf(stderr, "roam_host retarget: %s\n", roam_context_last_error(ctx));
  roam_context_destroy(ctx);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const char* command = argc > 1 ? argv[1] : "";
  Args args;
  if (!ParseArgs(argc, argv, 2, &args)) return 2;
  if (std::strcmp(command, "info") == 0) return Info();
  if (std::strcmp(command, "retarget") == 0) return Retarget(args);
  if (std::strcmp(command, "goal") == 0) return Goal(args);
  if (std::strcmp(command, "animate") == 0) return Animate(args);
  std::fprintf(stderr,
               "usage: roam_host <command> [options]\n"
               "  info                                   versions, canonical skeleton, model bundle\n"
               "  retarget --input CLIP --out FILE.gltf  import a .bvh (or .amc with --asf FILE), retarget onto the\n"
               "           [--asf FILE] [--bvh FILE.bvh]  canonical skeleton, write glTF (and BVH)\n"
               "           [--fps N]\n"
               "  goal --object FILE(.obj|.gltf|.glb)     goal pose on a seat (see samples/host/goal_command.cpp)\n"
               "       --out pose.json [--gltf FILE] [--action sit|lie] [--category chair|sofa|stool] [--yaw DEG]\n"
               "       [--translate X,Y,Z] [--seed N] [--threads N] [--bundle FILE.roam]\n"
               "  animate --object FILE --out anim.json   a character walks to the seat and sits or lies on it\n"
               "       [--gltf FILE] [--action sit|lie] [--start X,Z] [--start-yaw DEG] [--frames N] [--seed N]\n");
  return 2;
}
