// glTF / GLB bytes -> ImportGltfMeshFile. The importer has only a path entry point
// (io/gltf_mesh_import.h), and runtime code stays as it is, so each input is written to a
// file in a private folder under /dev/shm (memory, no disk) and imported from there. The
// name ends in .gltf; the importer decides binary or JSON from the content ("glTF" magic),
// so GLB inputs take the binary path all the same. External buffer URIs resolve in that
// folder, which holds nothing else: relative "in.gltf" reads the input itself back.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_checks.h"
#include "io/gltf_mesh_import.h"

namespace {

std::string& InputPath() {
  static std::string path;
  return path;
}

void RemoveFolder() {
  std::error_code ignored;
  if (!InputPath().empty()) std::filesystem::remove_all(std::filesystem::path(InputPath()).parent_path(), ignored);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::string folder = std::string(base) + "/roam_fuzz_gltf_" + std::to_string(getpid());
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    std::fprintf(stderr, "fuzz_gltf: cannot create %s\n", folder.c_str());
    std::abort();
  }
  InputPath() = folder + "/in.gltf";
  std::atexit(RemoveFolder);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FILE* file = std::fopen(InputPath().c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);

  roam::TriangleMesh mesh;
  mesh.indices.push_back(12345);  // a marker: the importer must reset *out, success or not
  const roam::Status status = roam::ImportGltfMeshFile(InputPath(), &mesh);
  roam::fuzz::CheckStatus(status);
  if (status.ok()) {
    roam::fuzz::CheckMesh(mesh);
    ROAM_FUZZ_CHECK(!mesh.indices.empty());
  } else {
    ROAM_FUZZ_CHECK(mesh.positions.empty() && mesh.indices.empty());
  }
  return 0;
}
