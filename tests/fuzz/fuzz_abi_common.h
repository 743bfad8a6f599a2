// Shared set-up of the ABI targets: one context for the whole run, loaded once from a bundle
// (ROAM_FUZZ_BUNDLE in the environment overrides the target's choice), and a little reader
// that turns the fuzz bytes into fields.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "roam.h"

namespace roam::fuzz {

// The first call decides the bundle; later calls return the same context.
inline roam_context* SharedContext(const char* bundle_path = nullptr) {
  static roam_context* context = [bundle_path] {
    const char* path = std::getenv("ROAM_FUZZ_BUNDLE");
    if (path == nullptr || path[0] == '\0') path = bundle_path;
    roam_context_desc desc = roam_context_desc_default();
    desc.bundle_path = path;
    desc.worker_threads = 1;
    roam_context* created = nullptr;
    const roam_result r = roam_context_create(&desc, &created);
    if (r != ROAM_OK || path == nullptr) {
      std::fprintf(stderr, "fuzz: cannot create a context on %s: %s\n", path ? path : "(no bundle)", roam_result_string(r));
      std::abort();
    }
    std::fprintf(stderr, "fuzz: context on %s\n", path);
    return created;
  }();
  return context;
}

// Reads fixed-size fields from the front of the input; past its end, fields read as zero.
class FieldReader {
 public:
  FieldReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  template <typename T>
  T Take() {
    T value{};
    unsigned char bytes[sizeof(T)] = {};
    for (size_t i = 0; i < sizeof(T) && pos_ < size_; ++i) bytes[i] = data_[pos_++];
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }
  const uint8_t* rest() const { return data_ + pos_; }
  size_t rest_size() const { return size_ - pos_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// Every failure through the ABI is a negative code with a message in last_error.
inline void CheckAbiError(roam_context* context, roam_result r) {
  if (r >= 0) return;
  const char* message = roam_context_last_error(context);
  if (message == nullptr || message[0] == '\0') {
    std::fprintf(stderr, "fuzz invariant broken: %s without a last_error message\n", roam_result_string(r));
    std::abort();
  }
}

}  // namespace roam::fuzz
