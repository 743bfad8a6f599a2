// The inverse of NdfModelData: a libtorch NdfNet with the weights of a bundle's "ndf" model,
// for tools that need autograd through a trained field (the libtorch goal-pose reference).
#pragma once
#include "bundle/model_bundle.h"
#include "ndf/ndf_net.h"

namespace roam::train {

// The errors of ndf::LoadNdfModel, and ROAM_ERROR_PARSE for a tensor the net has but the
// bundle lacks or sizes differently.
Status LoadNdfNet(const bundle::ModelData& data, NdfNet* out);

}  // namespace roam::train
