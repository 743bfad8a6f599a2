#include "ndf/ndf_load.h"

#include "ndf/ndf_bundle.h"

namespace roam::train {

Status LoadNdfNet(const bundle::ModelData& data, NdfNet* out) {
  // The runtime's loader is the one reader of the config keys (and checks them all).
  ndf::NdfModel runtime_model;
  ROAM_RETURN_IF_ERROR(ndf::LoadNdfModel(data, &runtime_model));
  const ndf::NdfConfig& c = runtime_model.config;
  NdfSizes s;
  s.knn_k = c.knn_k;
  s.channels = c.channels;
  s.encoder_blocks = c.encoder_blocks;
  s.latent = c.latent;
  s.hidden = c.hidden;
  s.decoder_blocks = c.decoder_blocks;
  s.leaky_slope = c.leaky_slope;
  s.encode_points = c.encode_points;
  s.pooled_normalisation = c.pooled_normalisation;
  s.latent_normalisation = c.latent_normalisation;
  NdfNet net(s);
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : net->NamedTensors()) {
    const bundle::TensorData* t = data.FindTensor(name);
    if (t == nullptr || static_cast<int64_t>(t->data.size()) != tensor.numel()) {
      return Status::Error(ROAM_ERROR_PARSE, "ndf model '" + data.name + "': tensor " + name + " is missing or of another size");
    }
    tensor.copy_(torch::from_blob(const_cast<float*>(t->data.data()), tensor.sizes(), torch::kFloat32));
  }
  *out = net;
  return Status::Ok();
}

}  // namespace roam::train
