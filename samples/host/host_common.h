// What the sample host's commands share: "--name value" arguments and context creation.
#pragma once
#include <cstdint>
#include <cstdio>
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

// Shared by the commands that print poses (goal_command.cpp).
bool ParseVec3(const char* text, float out[3]);  // "x,y,z"
void WriteFloats(std::FILE* f, const float* v, int n);  // [a, b, ...]
// The pose.json object of a goal result (no trailing newline), as `roam_host goal` writes it.
void WritePoseObject(std::FILE* f, const roam_skeleton_info& skeleton, const roam_goal_result& r);

int Goal(const Args& args);     // roam_host goal
int Animate(const Args& args);  // roam_host animate
