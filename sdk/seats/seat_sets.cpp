#include "seats/seat_sets.h"

#include <algorithm>
#include <filesystem>

#include "geometry/surface_sampling.h"
#include "io/file_io.h"
#include "io/gltf_mesh_import.h"
#include "seats/seat_generator.h"

namespace roam::sdk {
namespace fs = std::filesystem;

Status LoadSeatFolder(const std::string& dir, std::vector<NamedSeat>* out) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) return Status::Error(ROAM_ERROR_IO, "LoadSeatFolder: no folder " + dir);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, error)) {
    if (e.path().extension() == ".obj") files.push_back(e.path());
  }
  if (files.empty()) return Status::Error(ROAM_ERROR_IO, "LoadSeatFolder: no .obj files in " + dir);
  std::sort(files.begin(), files.end());
  std::string manifest;
  (void)io::ReadWholeFile((fs::path(dir) / "manifest.json").string(), &manifest);  // optional
  out->clear();
  for (const fs::path& f : files) {
    NamedSeat seat;
    seat.name = f.stem().string();
    // The manifest's category of this file ("category": "sofa"), found by text search: the
    // entry that names the file, then the first "category" key after it.
    const size_t at = manifest.find("\"" + f.filename().string() + "\"");
    const size_t key = at == std::string::npos ? std::string::npos : manifest.find("\"category\"", at);
    if (key != std::string::npos) {
      const size_t q1 = manifest.find('"', key + 10), q2 = q1 == std::string::npos ? q1 : manifest.find('"', q1 + 1);
      if (q2 != std::string::npos) seat.category = manifest.substr(q1 + 1, q2 - q1 - 1);
    }
    ROAM_RETURN_IF_ERROR(ImportMeshFile(f.string(), &seat.mesh));
    out->push_back(std::move(seat));
  }
  return Status::Ok();
}

Status ProceduralSeats(int count, uint64_t first_seed, const std::string& category, std::vector<NamedSeat>* out) {
  std::optional<SeatCategory> chosen;
  if (!category.empty()) {
    chosen = ParseSeatCategory(category);
    if (!chosen) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "ProceduralSeats: unknown category " + category);
  }
  out->clear();
  for (int i = 0; i < count; ++i) {
    const uint64_t seed = first_seed + i;
    GeneratedSeat g = chosen ? GenerateSeat(*chosen, seed) : RandomSeat(seed);
    const std::string name = SeatCategoryName(g.params.category);
    out->push_back({name + "_" + std::to_string(seed), name, g.shape.ToMesh()});
  }
  return Status::Ok();
}

uint64_t NameSeed(const std::string& name) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string ReferenceKind(const std::string& category) {
  if (category.find("sofa") != std::string::npos || category.find("couch") != std::string::npos ||
      category.find("chaise") != std::string::npos) {
    return "sofa";
  }
  return category == "stool" || category == "bench" ? "stool" : "chair";
}

std::vector<const gps::PreparedReference*> PickReferences(std::span<const gps::PreparedReference> prepared, const std::string& category,
                                                          const std::string& action, bool any_pair) {
  const std::string kind = ReferenceKind(category);
  std::vector<const gps::PreparedReference*> out;
  for (const auto& p : prepared) {
    if (gps::GoalActionName(p.source.action) == action && (any_pair || p.source.category == kind)) out.push_back(&p);
  }
  if (out.empty()) {
    for (const auto& p : prepared) {
      if (gps::GoalActionName(p.source.action) == action) out.push_back(&p);
    }
  }
  return out;
}

Status SampleSeatCloud(const NamedSeat& seat, PointCloud* out) {
  SurfaceSamplingOptions sampling;
  sampling.count = 2000;
  sampling.seed = 7 + NameSeed(seat.name);  // by name: a seat gets the same cloud in any folder
  return SampleSurface(seat.mesh, sampling, out);
}

}  // namespace roam::sdk
