#include "ndf/ndf_load.h"

namespace roam::train {

Status LoadNdfNet(const bundle::ModelData& data, NdfNet* out) {
  NdfSizes s;
  int64_t pooled = 0, latent_norm = 0;
  double slope = 0.2;
  ROAM_RETURN_IF_ERROR(data.config.GetInt("knn_k", &s.knn_k));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("channels", &s.channels));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("encoder_blocks", &s.encoder_blocks));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("latent", &s.latent));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("hidden", &s.hidden));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("decoder_blocks", &s.decoder_blocks));
  ROAM_RETURN_IF_ERROR(data.config.GetFloat("leaky_slope", &slope));
  ROAM_RETURN_IF_ERROR(data.config.GetIntOr("encode_points", int64_t{0}, &s.encode_points));
  ROAM_RETURN_IF_ERROR(data.config.GetIntOr("pooled_normalisation", int64_t{0}, &pooled));
  ROAM_RETURN_IF_ERROR(data.config.GetIntOr("latent_normalisation", int64_t{0}, &latent_norm));
  s.leaky_slope = slope;
  s.pooled_normalisation = pooled != 0;
  s.latent_normalisation = latent_norm != 0;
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
