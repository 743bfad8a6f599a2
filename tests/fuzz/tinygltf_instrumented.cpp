// tinygltf's implementation compiled into the fuzz build, so the glTF target gets coverage
// feedback and AddressSanitizer checks inside the parser too. Debian ships tinygltf as a
// prebuilt shared library (libtinygltf.so, no instrumentation): linked as-is, libFuzzer would
// only see our importer's branches and ASan would miss out-of-bounds accesses made by
// tinygltf's own code. CMakeLists.txt puts this file behind the TinyGLTF::TinyGLTF name the
// runtime links.
//
// Debian does not ship stb_image, and the runtime never decodes images (SkipImage in
// io/gltf_mesh_import.cpp; the exporter embeds none), so image support is compiled out and
// the two default callbacks the TinyGLTF class refers to become stubs that refuse.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

namespace tinygltf {

bool LoadImageData(Image*, const int, std::string* err, std::string*, int, int, const unsigned char*, int, void*) {
  if (err) *err += "image decoding is not built into the fuzz build\n";
  return false;
}

bool WriteImageData(const std::string*, const std::string*, const Image*, bool, std::string*, void*) { return false; }

}  // namespace tinygltf
