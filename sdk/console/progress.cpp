#include "console/progress.h"

#include <cstdio>

namespace roam::sdk {

ProgressBar::ProgressBar(int64_t first_step, int64_t total_steps)
    : first_step_(first_step), total_steps_(total_steps), start_(std::chrono::steady_clock::now()) {}

double ProgressBar::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::Update(int64_t step, const std::vector<std::pair<std::string, double>>& figures) {
  const auto now = std::chrono::steady_clock::now();
  if (step + 1 < total_steps_ && now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  const double elapsed = ElapsedSeconds();
  const double done = static_cast<double>(step + 1 - first_step_);
  const double rate = done > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_steps_ - step - 1) / rate : 0.0;
  constexpr int kWidth = 24;
  const int filled = total_steps_ > 0 ? static_cast<int>(kWidth * (step + 1) / total_steps_) : 0;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r[%s] %lld/%lld", bar.c_str(), static_cast<long long>(step + 1), static_cast<long long>(total_steps_));
  for (const auto& [name, value] : figures) std::fprintf(stderr, " %s %.4f", name.c_str(), value);
  std::fprintf(stderr, " | %.2f it/s, ETA %dm%02ds   ", rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
  std::fflush(stderr);
}

void ProgressBar::Finish() { std::fprintf(stderr, "\n"); }

}  // namespace roam::sdk
