// Batches of occupancy examples (sdk/seats) as tensors for the NDF trainer.
#pragma once
#include <torch/torch.h>

#include <vector>

#include "seats/occupancy_dataset.h"

namespace roam::train {

struct NdfBatch {
  torch::Tensor cloud;    // (B, P, 3) normalised
  torch::Tensor queries;  // (B, Q, 3) normalised
  torch::Tensor labels;   // (B, Q) float 0/1
};

// How a cloud is reduced to the batch's point count: farthest-point sampling (what the runtime
// does, docs/ndf.md §4) or a seeded uniform random subset (kept to measure the difference).
enum class Subset { kFarthestPoint, kRandom };

// Stacks examples; each cloud is reduced to `points` and the subset and queries are
// normalised again by the subset's own centre and scale. Every cloud must have at least
// `points` points and the same query count. `seed` drives the random subset only.
NdfBatch StackExamples(const std::vector<sdk::OccupancyExample>& examples, int points, uint64_t seed,
                       Subset subset = Subset::kFarthestPoint);

}  // namespace roam::train
