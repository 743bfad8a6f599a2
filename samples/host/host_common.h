// What the sample host's commands share: "--name value" arguments and context creation.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "roam.h"

#ifndef ROAM_DEFAULT_BUNDLE
#define ROAM_DEFAULT_BUNDLE "roam_default.roam"
#endif
inline constexpr const char* kDefaultBundlePath = ROAM_DEFAULT_BUNDLE;

// --name value pairs after the subcommand.
struct Args {
  std::vector<std::pair<std::string, std::string>> values;
  const char* Get(const char* name) const {
    for (const auto& [k, v] : values) {
      if (k == name) return v.c_str();
    }
    return nullptr;
  }
};

// A context whose log errors go to stderr, with the bundle loaded when bundle_path is set;
// exits the process on failure (a sample may be blunt).
roam_context* CreateContext(const char* bundle_path, uint32_t worker_threads);

int Goal(const Args& args);  // roam_host goal
