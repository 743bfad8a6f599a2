#include "ndf/ndf_data.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "geometry/farthest_point_sampling.h"
#include "ndf/normalisation.h"

namespace roam::train {

NdfBatch StackExamples(const std::vector<sdk::OccupancyExample>& examples, int points, uint64_t seed, Subset subset_rule) {
  const int64_t batch = static_cast<int64_t>(examples.size());
  const int64_t queries = static_cast<int64_t>(examples.front().queries.size());
  NdfBatch out{torch::empty({batch, points, 3}), torch::empty({batch, queries, 3}), torch::empty({batch, queries})};
  auto cloud = out.cloud.accessor<float, 3>();
  auto query = out.queries.accessor<float, 3>();
  auto label = out.labels.accessor<float, 2>();
  std::mt19937_64 rng(seed);
  std::vector<int> order;
  std::vector<math::Vec3> subset;
  std::vector<float> scratch;
  for (int64_t b = 0; b < batch; ++b) {
    const auto& e = examples[b];
    order.resize(e.cloud.size());
    std::iota(order.begin(), order.end(), 0);
    if (subset_rule == Subset::kFarthestPoint) {  // what the runtime encodes (docs/ndf.md §4)
      scratch.resize(e.cloud.size());
      FarthestPointSample(e.cloud, points, order, scratch);
    } else {  // partial Fisher-Yates: the first `points` entries are a uniform random subset
      for (int i = 0; i < points; ++i) std::swap(order[i], order[i + rng() % (order.size() - i)]);
    }
    // Normalise again by the subset's own centre and scale (docs/ndf.md §1), as the runtime
    // does for whatever cloud it is given: with the full cloud's normalisation the subset's
    // mean is off by ~1/sqrt(points) and the encoder's near-linear part turns that offset
    // into a latent that changes completely from one subsample to the next.
    subset.resize(static_cast<size_t>(points));
    for (int i = 0; i < points; ++i) subset[i] = e.cloud[order[i]];
    ndf::Normalisation renorm;
    if (!ndf::ComputeNormalisation(subset, &renorm).ok()) renorm = ndf::Normalisation{};  // a degenerate subset: keep as is
    for (int i = 0; i < points; ++i) {
      const math::Vec3 p = renorm.Apply(subset[i]);
      for (int a = 0; a < 3; ++a) cloud[b][i][a] = p[a];
    }
    for (int64_t i = 0; i < queries; ++i) {
      const math::Vec3 q = renorm.Apply(e.queries[i]);
      for (int a = 0; a < 3; ++a) query[b][i][a] = q[a];
      label[b][i] = static_cast<float>(e.labels[i]);
    }
  }
  return out;
}

}  // namespace roam::train
