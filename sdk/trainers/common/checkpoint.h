// Trainer checkpoints: network, optimiser state and step in one libtorch archive, written
// to a temporary file and renamed so a crash never leaves a half-written checkpoint.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace roam::train {

template <class Net, class Optimizer>
void SaveCheckpoint(const std::string& path, Net& net, Optimizer& optimizer, int64_t step) {
  torch::serialize::OutputArchive archive;
  net->save(archive);
  torch::serialize::OutputArchive state;
  optimizer.save(state);
  archive.write("optimizer", state);
  archive.write("step", torch::tensor(step));
  const std::string temp = path + ".tmp";
  archive.save_to(temp);
  std::filesystem::rename(temp, path);
}

// Returns the step the checkpoint was saved at.
template <class Net, class Optimizer>
int64_t LoadCheckpoint(const std::string& path, Net& net, Optimizer& optimizer) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  net->load(archive);
  torch::serialize::InputArchive state;
  archive.read("optimizer", state);
  optimizer.load(state);
  torch::Tensor step;
  archive.read("step", step);
  return step.item<int64_t>();
}

}  // namespace roam::train
