// libtorch tensors as bundle tensors (row-major float32), for every trainer's exporter.
#pragma once
#include <torch/torch.h>

#include <string>

#include "bundle/model_bundle.h"

namespace roam::train {

// A 0-dim tensor becomes shape {1}.
inline bundle::TensorData ToTensorData(const std::string& name, const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous().cpu();
  bundle::TensorData out;
  out.name = name;
  for (int64_t d : c.sizes()) out.shape.push_back(static_cast<int32_t>(d));
  if (c.dim() == 0) out.shape.push_back(1);
  out.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return out;
}

}  // namespace roam::train
