// roam-motiondb: builds the l-NSM motion database from the shared mocap folder and reports
// what it holds (docs/motion-database.md). The trainer builds the same database in memory;
// this tool is for looking at it.
//   roam-motiondb --data ../shared/data [--annotations sdk/motiondb/annotations]
//                 [--max-clips N] [--json FILE]       summary: clips, frames, minutes per action
//   roam-motiondb --data ../shared/data --profile 113_15 [--every 5]
//                 one clip, frame by frame: hip height, speed, sole heights, contacts, actions
//                 (what the annotation files were written from)
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "motiondb/motion_database.h"
#include "motiondb/motion_labels.h"
#include "motiondb/motion_sources.h"

namespace {

using namespace roam;
using namespace roam::sdk;

const char* kActionNames[] = {"idle", "walk", "sit", "lie"};

int Usage() {
  std::fprintf(stderr,
               "usage: roam-motiondb --data DIR [--annotations DIR] [--max-clips N] [--json FILE]\n"
               "       roam-motiondb --data DIR [--annotations DIR] --profile CLIP [--every N]\n");
  return 2;
}

int Profile(const MotionDatabaseOptions& o, const std::string& name, int every) {
  std::vector<MotionSource> sources;
  Status s = ListMotionSources(o.data_dir, &sources);
  for (const MotionSource& source : sources) {
    if (source.name != name) continue;
    LabelledClip c;
    c.name = name;
    ClipAnnotation a;
    s = LoadAnnotatedClip(source, o.annotation_dir, &c.clip, &a);
    if (s.ok()) s = LabelClip(a, o.labels, &c);
    if (!s.ok()) return std::fprintf(stderr, "roam-motiondb: %s\n", s.message.c_str()), 1;
    std::printf("# %s: %d frames at %.0f fps\n# frame  hips_y  speed  sole_l  sole_r  contact  phase  idle walk sit lie\n", name.c_str(),
                c.FrameCount(), c.clip.fps);
    for (int f = 0; f < c.FrameCount(); f += every) {
      const math::Vec3* p = c.Positions(f);
      const int g = f > 0 ? f - 1 : 0;
      const float speed = (c.roots[f].position - c.roots[g].position).norm() * c.clip.fps;
      auto sole = [&](int ankle, int toe) { return std::min(p[toe].y(), p[ankle].y() - kCanonicalAnkleHeight); };
      const auto& v = c.actions[f];
      std::printf("%6d  %6.3f  %5.2f  %6.3f  %6.3f  %d%d      %5.2f  %4.2f %4.2f %4.2f %4.2f%s\n", f, p[kHips].y(), speed,
                  sole(kLeftFoot, kLeftToeBase), sole(kRightFoot, kRightToeBase), int(c.contacts[f][0]), int(c.contacts[f][1]),
                  c.phase[f], v[0], v[1], v[2], v[3], f == a.goal_frame ? "  <- goal" : "");
    }
    return 0;
  }
  std::fprintf(stderr, "roam-motiondb: no clip named %s under %s/mocap\n", name.c_str(), o.data_dir.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  MotionDatabaseOptions o;
  o.annotation_dir = ROAM_MOTIONDB_ANNOTATIONS;
  std::string profile, json;
  int every = 5;
  for (int i = 1; i < argc; ++i) {
    auto value = [&](const char* flag) -> const char* {
      if (std::strcmp(argv[i], flag) != 0 || i + 1 >= argc) return nullptr;
      return argv[++i];
    };
    if (const char* v = value("--data")) o.data_dir = v;
    else if (const char* v = value("--annotations")) o.annotation_dir = v;
    else if (const char* v = value("--max-clips")) o.max_clips_per_dataset = std::atoi(v);
    else if (const char* v = value("--profile")) profile = v;
    else if (const char* v = value("--every")) every = std::max(1, std::atoi(v));
    else if (const char* v = value("--json")) json = v;
    else return Usage();
  }
  if (o.data_dir.empty()) return Usage();
  if (!profile.empty()) return Profile(o, profile, every);

  MotionDatabase db;
  Status s = BuildMotionDatabase(o, &db);
  if (!s.ok()) return std::fprintf(stderr, "roam-motiondb: %s\n", s.message.c_str()), 1;
  int validation_frames = 0;
  for (const LabelledClip& c : db.clips) validation_frames += c.validation ? c.FrameCount() : 0;
  std::printf("%d source clips -> %zu clips with augmentation, %d frames (%.1f min), %d held out for validation\n",
              db.source_clips, db.clips.size(), db.TotalFrames(), db.TotalFrames() / 30.0 / 60.0, validation_frames);
  std::printf("%-6s %10s %10s\n", "action", "recorded", "augmented");
  for (int a = 0; a < lnsm::kActionCount; ++a)
    std::printf("%-6s %8.2f m %8.2f m\n", kActionNames[a], db.source.minutes[a], db.augmented.minutes[a]);
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"source_clips\":" << db.source_clips << ",\"clips\":" << db.clips.size() << ",\"frames\":" << db.TotalFrames()
      << ",\"validation_frames\":" << validation_frames << ",\"minutes\":{";
    for (int a = 0; a < lnsm::kActionCount; ++a)
      f << (a ? "," : "") << "\"" << kActionNames[a] << "\":{\"recorded\":" << db.source.minutes[a]
        << ",\"augmented\":" << db.augmented.minutes[a] << "}";
    f << "}}\n";
    if (!f) return std::fprintf(stderr, "roam-motiondb: cannot write %s\n", json.c_str()), 1;
  }
  return 0;
}
