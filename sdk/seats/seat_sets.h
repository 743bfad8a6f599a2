// The seats the offline tools solve goal poses on, loaded one way for all of them
// (roam-goalcheck, roam-eval): a folder of OBJ files with a manifest.json naming each one's
// category (the 36 shared seats, sdk/data/seats), or procedural seats from given seeds.
// Also the choices that go with a seat: its reference pairs and its surface cloud.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "geometry/mesh.h"
#include "gps/goal_solver.h"

namespace roam::sdk {

struct NamedSeat {
  std::string name;      // file stem, or "<category>_<seed>"
  std::string category;  // the manifest's word ("sofa", "armchair", ...) or the generator's
  TriangleMesh mesh;     // front +Z, floor y = 0
};

// Every *.obj in `dir`, sorted by name; a category from `dir`/manifest.json when it lists the
// file ("category": "..."), else empty. ROAM_ERROR_IO for a missing folder or one without
// OBJ files; the mesh importer's errors pass through.
Status LoadSeatFolder(const std::string& dir, std::vector<NamedSeat>* out);

// Seats GenerateSeat(category, seed) (or RandomSeat(seed) when `category` is empty) for
// seeds first, first + 1, ... as meshes. ROAM_ERROR_INVALID_ARGUMENT for an unknown category.
Status ProceduralSeats(int count, uint64_t first_seed, const std::string& category, std::vector<NamedSeat>* out);

// FNV-1a of a seat's name: seeds that follow a seat into any folder or order.
uint64_t NameSeed(const std::string& name);

// Which reference pairs suit a seat: "sofa" for sofas, couches and chaises, "stool" for
// stools and benches, else "chair".
std::string ReferenceKind(const std::string& category);

// The prepared pairs of `action` ("sit", "lie") whose category is the seat's reference kind,
// or with any_pair every pair of the action (the solver then picks by energy, as the service
// does for ROAM_SEAT_ANY); every pair of the action when none matches the kind.
std::vector<const gps::PreparedReference*> PickReferences(std::span<const gps::PreparedReference> prepared, const std::string& category,
                                                          const std::string& action, bool any_pair);

// The seat's surface cloud as the tools solve on it: 2000 points, seeded by the seat's name.
Status SampleSeatCloud(const NamedSeat& seat, PointCloud* out);

}  // namespace roam::sdk
