// The motion clips of the shared data folder (DESIGN.md §6), found by name and loaded onto
// the canonical skeleton at the runtime rate.
#pragma once
#include <string>
#include <vector>

#include "common/status.h"
#include "motion/clip.h"

namespace roam::sdk {

struct MotionSource {
  std::string dataset;  // "bandai", "cmu", "hdm05"
  std::string name;     // file stem, e.g. "113_15", "HDM_bd_lieDownFloor_001_120"
  std::string path;     // .bvh or .amc
  std::string asf_path; // HDM05 only: the actor's skeleton
};

// Every clip under `data_dir`/mocap/{bandai,cmu,hdm05} (or `data_dir`/{bandai,...} when there
// is no mocap folder, as in sdk/data/motion), sorted by dataset then name so the
// database is the same on every machine. A missing dataset folder is skipped; no clip at
// all is ROAM_ERROR_IO.
Status ListMotionSources(const std::string& data_dir, std::vector<MotionSource>* out);

// Import + retarget to the canonical skeleton at 30 fps.
Status LoadCanonicalClip(const MotionSource& source, Clip* out);

}  // namespace roam::sdk
