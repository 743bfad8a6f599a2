#include "ndf/ndf_config.h"

#include <cmath>
#include <string>

namespace roam::ndf {
namespace {

// Upper bounds keep every buffer size well inside int and catch garbage configs early.
constexpr int kMaxWidth = 4096;
constexpr int kMaxBlocks = 64;

Status CheckRange(const char* name, int value, int low, int high) {
  if (value < low || value > high) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, std::string("NDF config: ") + name + " = " + std::to_string(value) +
                                                          " is outside [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return Status::Ok();
}

}  // namespace

Status NdfConfig::Validate() const {
  ROAM_RETURN_IF_ERROR(CheckRange("knn_k", knn_k, 1, 256));
  ROAM_RETURN_IF_ERROR(CheckRange("channels", channels, 1, kMaxWidth));
  ROAM_RETURN_IF_ERROR(CheckRange("encoder_blocks", encoder_blocks, 0, kMaxBlocks));
  ROAM_RETURN_IF_ERROR(CheckRange("latent", latent, 1, kMaxWidth));
  ROAM_RETURN_IF_ERROR(CheckRange("hidden", hidden, 1, kMaxWidth));
  ROAM_RETURN_IF_ERROR(CheckRange("decoder_blocks", decoder_blocks, 0, kMaxBlocks));
  if (encode_points != 0) ROAM_RETURN_IF_ERROR(CheckRange("encode_points", encode_points, knn_k, 65536));
  if (!(leaky_slope >= 0.0f && leaky_slope <= 1.0f)) {
    return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, "NDF config: leaky_slope = " + std::to_string(leaky_slope) + " is outside [0, 1]");
  }
  return Status::Ok();
}

}  // namespace roam::ndf
