#include "ndf/ndf_bundle.h"

#include <string>
#include <utility>

namespace roam::ndf {

Status LoadNdfModel(const bundle::ModelData& data, NdfModel* out) {
  if (out == nullptr) return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "LoadNdfModel: out is null");
  if (data.kind != "ndf") return Status::Error(ROAM_ERROR_UNSUPPORTED, "model '" + data.name + "' is a '" + data.kind + "', not an ndf");
  NdfModel model;
  NdfConfig& c = model.config;
  ROAM_RETURN_IF_ERROR(data.config.GetInt("knn_k", &c.knn_k));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("channels", &c.channels));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("encoder_blocks", &c.encoder_blocks));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("latent", &c.latent));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("hidden", &c.hidden));
  ROAM_RETURN_IF_ERROR(data.config.GetInt("decoder_blocks", &c.decoder_blocks));
  ROAM_RETURN_IF_ERROR(data.config.GetIntOr("encode_points", 0, &c.encode_points));
  double slope = 0.0;
  ROAM_RETURN_IF_ERROR(data.config.GetFloat("leaky_slope", &slope));
  c.leaky_slope = static_cast<float>(slope);
  std::string rule;
  ROAM_RETURN_IF_ERROR(data.config.GetString("normalisation", &rule));
  if (rule != "mean_distance") {
    return Status::Error(ROAM_ERROR_UNSUPPORTED, "model '" + data.name + "' uses normalisation '" + rule +
                                                     "'; this runtime implements 'mean_distance' (docs/ndf.md §1)");
  }
  for (auto [key, flag] : {std::pair{"pooled_normalisation", &c.pooled_normalisation}, std::pair{"latent_normalisation", &c.latent_normalisation}}) {
    int64_t value = 0;
    ROAM_RETURN_IF_ERROR(data.config.GetIntOr(key, int64_t{0}, &value));
    if (value != 0 && value != 1) {
      return Status::Error(ROAM_ERROR_PARSE, "model '" + data.name + "': config " + key + " = " + std::to_string(value) + " is not 0 or 1");
    }
    *flag = value == 1;
  }
  ROAM_RETURN_IF_ERROR(c.Validate());
  for (const bundle::TensorData& t : data.tensors) {
    const std::vector<int> shape(t.shape.begin(), t.shape.end());
    Status s = model.weights.SetTensor(t.name, shape, t.data);
    if (!s.ok()) return Status::Error(ROAM_ERROR_PARSE, "model '" + data.name + "': " + s.message);
  }
  if (Status s = model.Validate(); !s.ok()) return Status::Error(ROAM_ERROR_PARSE, "model '" + data.name + "': " + s.message);
  *out = std::move(model);
  return Status::Ok();
}

}  // namespace roam::ndf
