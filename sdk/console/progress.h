// A one-line terminal progress bar for the offline tools (trainers, roam-eval): step, named
// figures, rate and ETA, on stderr.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace roam::sdk {

class ProgressBar {
 public:
  ProgressBar(int64_t first_step, int64_t total_steps);
  // Redraws the line (at most ~4 times a second) with figures like {"loss", 0.31}.
  void Update(int64_t step, const std::vector<std::pair<std::string, double>>& figures);
  // Ends the line so later output starts on a fresh one.
  void Finish();
  double ElapsedSeconds() const;

 private:
  int64_t first_step_, total_steps_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace roam::sdk
