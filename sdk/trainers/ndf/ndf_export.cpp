#include "ndf/ndf_export.h"

#include "common/tensor_data.h"
#include "ndf/ndf_encoder.h"

namespace roam::train {
namespace {

torch::Tensor PointsTensor(const std::vector<math::Vec3>& points) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(points.size()), 3});
  auto a = t.accessor<float, 2>();
  for (size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) a[i][k] = points[i][k];
  }
  return t;
}

}  // namespace

bundle::ModelData NdfModelData(NdfNet& net, const std::string& name) {
  bundle::ModelData m;
  m.name = name;
  m.kind = "ndf";
  const NdfSizes& s = net->sizes;
  m.config.SetInt("knn_k", s.knn_k);
  m.config.SetInt("channels", s.channels);
  m.config.SetInt("encoder_blocks", s.encoder_blocks);
  m.config.SetInt("latent", s.latent);
  m.config.SetInt("hidden", s.hidden);
  m.config.SetInt("decoder_blocks", s.decoder_blocks);
  m.config.SetFloat("leaky_slope", s.leaky_slope);
  m.config.SetString("normalisation", "mean_distance");
  m.config.SetInt("encode_points", s.encode_points);
  m.config.SetInt("pooled_normalisation", s.pooled_normalisation ? 1 : 0);
  m.config.SetInt("latent_normalisation", s.latent_normalisation ? 1 : 0);
  for (const auto& [tensor_name, tensor] : net->NamedTensors()) m.tensors.push_back(ToTensorData(tensor_name, tensor));
  return m;
}

bundle::ModelData NdfParityData(NdfNet& net, const sdk::OccupancyExample& example, int query_count) {
  torch::NoGradGuard no_grad;
  // Half near-surface, half uniform queries, so both regimes are compared.
  std::vector<math::Vec3> queries;
  const int near = example.near_query_count, total = static_cast<int>(example.queries.size());
  for (int i = 0; i < query_count / 2 && i < near; ++i) queries.push_back(example.queries[i]);
  for (int i = near; i < total && static_cast<int>(queries.size()) < query_count; ++i) queries.push_back(example.queries[i]);

  // Back to world coordinates, then through the runtime's own normalisation, so both sides
  // start from the same floats.
  std::vector<math::Vec3> cloud_world, queries_world;
  for (const auto& p : example.cloud) cloud_world.push_back(example.norm.centre + example.norm.scale * p);
  for (const auto& p : queries) queries_world.push_back(example.norm.centre + example.norm.scale * p);
  // The runtime's own reduction (farthest-point subset), on the same world floats, then its
  // normalisation of the encoded points.
  ndf::NdfConfig config;
  config.encode_points = static_cast<int>(net->sizes.encode_points);
  std::vector<int> index(cloud_world.size());
  std::vector<float> scratch(cloud_world.size());
  std::vector<math::Vec3> subset(cloud_world.size());
  const std::span<const math::Vec3> encoded = ndf::EncodedPoints(config, cloud_world, index, scratch, subset);
  ndf::Normalisation norm;
  (void)ndf::ComputeNormalisation(encoded, &norm);  // a training example is never degenerate
  std::vector<math::Vec3> cloud_n, queries_n;
  for (const auto& p : encoded) cloud_n.push_back(norm.Apply(p));
  for (const auto& p : queries_world) queries_n.push_back(norm.Apply(p));
  const torch::Tensor cloud = PointsTensor(cloud_n).unsqueeze(0);
  const torch::Tensor q = PointsTensor(queries_n).unsqueeze(0);
  const torch::Tensor latent = net->Encode(cloud);
  torch::Tensor descriptors;
  const torch::Tensor logits = net->Decode(latent, q, &descriptors);

  bundle::ModelData m;
  m.name = "ndf_parity";
  m.kind = "ndf_parity";
  m.config.SetInt("seed", static_cast<int64_t>(example.seed));
  // World coordinates: the runtime recomputes the normalisation itself, as it will in use.
  m.tensors.push_back(ToTensorData("cloud_world", PointsTensor(cloud_world)));
  m.tensors.push_back(ToTensorData("queries_world", PointsTensor(queries_world)));
  m.tensors.push_back(ToTensorData("latent", latent.squeeze(0)));
  m.tensors.push_back(ToTensorData("logits", logits.squeeze(0)));
  m.tensors.push_back(ToTensorData("descriptors", descriptors.squeeze(0)));
  return m;
}

}  // namespace roam::train
