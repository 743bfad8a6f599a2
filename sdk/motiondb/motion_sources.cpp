#include "motiondb/motion_sources.h"

#include <algorithm>
#include <filesystem>

#include "io/motion_file.h"
#include "retarget/retarget.h"

namespace roam::sdk {
namespace fs = std::filesystem;

Status ListMotionSources(const std::string& data_dir, std::vector<MotionSource>* out) {
  out->clear();
  // The shared data folder (DIR/mocap/<dataset>) or a folder of datasets itself (sdk/data/motion).
  fs::path mocap = fs::path(data_dir) / "mocap";
  std::error_code exists_ec;
  if (!fs::is_directory(mocap, exists_ec)) mocap = fs::path(data_dir);
  for (const char* dataset : {"bandai", "cmu", "hdm05"}) {
    const fs::path dir = mocap / dataset;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<MotionSource> found;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const fs::path p = entry.path();
      const std::string ext = p.extension().string();
      if (ext != ".bvh" && ext != ".amc") continue;
      MotionSource source{dataset, p.stem().string(), p.string(), {}};
      if (ext == ".amc") {
        // HDM_<actor>_<motion>_<take>_<rate>.amc uses HDM_<actor>.asf.
        const std::string stem = p.stem().string();
        const size_t second = stem.find('_', 4);
        source.asf_path = (dir / (stem.substr(0, second) + ".asf")).string();
      }
      found.push_back(std::move(source));
    }
    std::sort(found.begin(), found.end(), [](const MotionSource& a, const MotionSource& b) { return a.name < b.name; });
    out->insert(out->end(), found.begin(), found.end());
  }
  if (out->empty()) return Status::Error(ROAM_ERROR_IO, "no motion clips under " + mocap.string());
  return Status::Ok();
}

Status LoadCanonicalClip(const MotionSource& source, Clip* out) {
  MotionFileRequest request;
  request.path = source.path;
  request.asf_path = source.asf_path;
  Clip imported;
  ROAM_RETURN_IF_ERROR(ImportMotionFile(request, &imported));
  RetargetReport report;
  Status s = RetargetToCanonical(imported, RetargetOptions{}, out, &report);
  if (!s.ok()) s.message = source.path + ": " + s.message;
  return s;
}

}  // namespace roam::sdk
