// Model bundle bytes -> bundle::ReadBundle (size, identifier, version, flatbuffers Verifier,
// decoding, content rules). On success: the bundle passes ValidateBundle, writes back
// (docs/bundle.md: the limits are shared "so a bundle written is always readable") and reads
// back equal; the same bytes at an odd address read the same (ReadBundle accepts any
// alignment). Models of the kinds the context loads at roam_context_create go through their
// loaders too (NDF, goal references, l-NSM), as a hostile bundle_path would.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "bundle/bundle_io.h"
#include "fuzz_checks.h"
#include "gps/goal_references.h"
#include "lnsm/lnsm_model.h"
#include "ndf/ndf_bundle.h"

namespace {

void CheckSameModels(const roam::bundle::ModelBundle& a, const roam::bundle::ModelBundle& b) {
  ROAM_FUZZ_CHECK(a.models == b.models);
  ROAM_FUZZ_CHECK(a.schema_version == b.schema_version);
}

void LoadModels(const roam::bundle::ModelBundle& bundle) {
  for (const roam::bundle::ModelData& model : bundle.models) {
    if (model.kind == "ndf") {
      roam::ndf::NdfModel ndf;
      roam::fuzz::CheckStatus(roam::ndf::LoadNdfModel(model, &ndf));
    } else if (model.kind == roam::gps::kGoalReferencesKind) {
      roam::gps::GoalReferenceSet set;
      roam::fuzz::CheckStatus(roam::gps::LoadGoalReferences(model, &set));
    } else if (model.kind == "lnsm") {
      roam::lnsm::LnsmModel lnsm;
      roam::fuzz::CheckStatus(roam::lnsm::LoadLnsmModel(model, &lnsm));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace rb = roam::bundle;
  rb::ModelBundle bundle;
  bundle.sdk_version = 0xDEADu;  // a marker: "out is replaced only on success"
  const roam::Status status = rb::ReadBundle(std::span<const uint8_t>(data, size), &bundle);
  roam::fuzz::CheckStatus(status);

  // The same bytes one byte off an 8-byte boundary: same answer.
  std::vector<uint8_t> shifted(size + 1);
  if (size > 0) std::memcpy(shifted.data() + 1, data, size);
  rb::ModelBundle shifted_bundle;
  const roam::Status shifted_status = rb::ReadBundle(std::span<const uint8_t>(shifted.data() + 1, size), &shifted_bundle);
  ROAM_FUZZ_CHECK(shifted_status.code == status.code);

  if (!status.ok()) {
    ROAM_FUZZ_CHECK(bundle.sdk_version == 0xDEADu && bundle.models.empty());
    return 0;
  }
  CheckSameModels(bundle, shifted_bundle);
  roam::fuzz::CheckStatus(rb::ValidateBundle(bundle, ROAM_ERROR_PARSE));
  ROAM_FUZZ_CHECK(rb::ValidateBundle(bundle, ROAM_ERROR_PARSE).ok());

  std::vector<uint8_t> written;
  const roam::Status write_status = rb::WriteBundle(bundle, &written);
  ROAM_FUZZ_CHECK(write_status.ok());
  rb::ModelBundle reread;
  ROAM_FUZZ_CHECK(rb::ReadBundle(written, &reread).ok());
  CheckSameModels(bundle, reread);

  LoadModels(bundle);
  return 0;
}
