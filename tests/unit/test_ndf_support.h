// Shared by the test_ndf*.cpp files: seat- and box-shaped clouds from the real surface
// sampler, random rigid motions, random models, query points around an object.
#pragma once
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "bundle/bundle_io.h"
#include "geometry/surface_sampling.h"
#include "math/types.h"
#include "ndf/ndf.h"
#include "ndf/ndf_bundle.h"
#include "test_paths.h"

namespace roam::test {

// Axis-aligned box [lo, hi] as 12 outward-facing triangles appended to `mesh`.
inline void AppendBox(const math::Vec3& lo, const math::Vec3& hi, TriangleMesh* mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  for (int i = 0; i < 8; ++i) mesh->positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh->indices.insert(mesh->indices.end(), {base + f[0], base + f[1], base + f[2]});
}

// A chair: seat slab, backrest, four legs (metres, Y up, floor at 0) — k-NN neighbourhoods
// with planes, edges and thin parts, unlike a Gaussian blob.
inline std::vector<math::Vec3> SeatCloud(int count, uint64_t seed) {
  TriangleMesh mesh;
  AppendBox({-0.22f, 0.42f, -0.22f}, {0.22f, 0.47f, 0.22f}, &mesh);   // seat
  AppendBox({-0.22f, 0.47f, -0.22f}, {0.22f, 0.95f, -0.18f}, &mesh);  // backrest
  for (const float x : {-0.20f, 0.17f}) {
    for (const float z : {-0.20f, 0.17f}) AppendBox({x, 0.0f, z}, {x + 0.03f, 0.42f, z + 0.03f}, &mesh);
  }
  PointCloud cloud;
  const Status status = SampleSurface(mesh, {count, seed}, &cloud);
  REQUIRE_MESSAGE(status.ok(), status.message);
  return cloud.points;
}

inline std::vector<math::Vec3> BoxCloud(int count, uint64_t seed, const math::Vec3& size) {
  TriangleMesh mesh;
  AppendBox(-0.5f * size, 0.5f * size, &mesh);
  PointCloud cloud;
  const Status status = SampleSurface(mesh, {count, seed}, &cloud);
  REQUIRE_MESSAGE(status.ok(), status.message);
  return cloud.points;
}

// Uniform rotation of SO(3) (normalised 4-D Gaussian quaternion).
inline math::Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix().cast<float>();
}

inline math::Vec3 RandomVector(std::mt19937_64& rng, float sigma) {
  std::normal_distribution<float> normal(0.0f, sigma);
  return {normal(rng), normal(rng), normal(rng)};
}

// Half the queries near the surface (cloud point + 3 cm noise), half in the padded box.
inline std::vector<math::Vec3> QueriesAround(const std::vector<math::Vec3>& cloud, int count, std::mt19937_64& rng) {
  math::Vec3 lo = cloud[0], hi = cloud[0];
  for (const math::Vec3& p : cloud) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const math::Vec3 pad = 0.2f * (hi - lo);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<size_t> pick(0, cloud.size() - 1);
  std::vector<math::Vec3> queries;
  for (int i = 0; i < count; ++i) {
    if (i % 2 == 0) {
      queries.push_back(cloud[pick(rng)] + RandomVector(rng, 0.03f));
    } else {
      const math::Vec3 u(unit(rng), unit(rng), unit(rng));
      queries.push_back(lo - pad + u.cwiseProduct(hi - lo + 2.0f * pad));
    }
  }
  return queries;
}

// Random weights at a scale that keeps activations O(1) and mixes both leaky-ReLU branches.
inline constexpr float kTestWeightScale = 1.7f;
// Mean pooling of equivariant features over a centred cloud cancels most of them: with
// InitRandom's scale alone ‖z_a‖ ~ 0.005 and the decoder barely sees the object. The gain
// on `enc.out.W` brings ‖z_a‖ to O(0.1–1), so symmetry and gradient tests exercise the latent.
inline constexpr float kTestLatentGain = 40.0f;

inline ndf::NdfModel RandomModel(uint64_t seed, float scale = kTestWeightScale, const ndf::NdfConfig& config = {}) {
  ndf::NdfModel model;
  model.config = config;
  model.weights.InitRandom(config, seed, scale);
  model.weights.enc_out_W *= kTestLatentGain;
  const Status status = model.Validate();
  REQUIRE_MESSAGE(status.ok(), status.message);
  return model;
}

inline ndf::ObjectLatent Encode(const ndf::NdfModel& model, const std::vector<math::Vec3>& cloud) {
  ndf::ObjectLatent latent;
  const Status status = ndf::EncodeCloud(model, cloud, &latent);
  REQUIRE_MESSAGE(status.ok(), status.message);
  return latent;
}

struct Evaluation {
  std::vector<float> logits, descriptors;
};

inline Evaluation Evaluate(const ndf::NdfModel& model, const ndf::ObjectLatent& latent, const std::vector<math::Vec3>& queries,
                           ndf::NdfQueryWorkspace* workspace = nullptr) {
  ndf::NdfQueryWorkspace local;
  if (workspace == nullptr) {
    REQUIRE(local.Prepare(model.config, static_cast<int>(queries.size())).ok());
    workspace = &local;
  }
  Evaluation out;
  out.logits.resize(queries.size());
  out.descriptors.resize(queries.size() * model.config.DescriptorDim());
  ndf::NdfEvaluateJob job;
  job.model = &model;
  job.latent = &latent;
  job.queries = queries;
  job.workspace = workspace;
  job.logits = out.logits;
  job.descriptors = out.descriptors;
  const Status status = job.Run();
  REQUIRE_MESSAGE(status.ok(), status.message);
  return out;
}

inline float MaxAbsDifference(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

inline float MaxAbs(const std::vector<float>& a) {
  float worst = 0.0f;
  for (const float v : a) worst = std::max(worst, std::abs(v));
  return worst;
}

// The shipped bundle's path (sdk/models/roam_default.roam), or "" with a message saying the
// test is skipped when the file is absent.
inline std::string ShippedBundleOrSkip() {
  const std::string path = SdkPath("models/roam_default.roam");
  if (std::filesystem::exists(path)) return path;
  MESSAGE("skipped: no trained model shipped yet (" << path << ")");
  return "";
}

// The NDF of the shipped bundle. False when the file is absent (ShippedBundleOrSkip); a file
// that is present must load.
inline bool LoadShippedNdf(ndf::NdfModel* model) {
  const std::string path = ShippedBundleOrSkip();
  if (path.empty()) return false;
  bundle::ModelBundle file;
  const Status read = bundle::ReadBundleFile(path, &file);
  REQUIRE_MESSAGE(read.ok(), read.message);
  const bundle::ModelData* data = nullptr;
  REQUIRE(file.GetModelByKind("ndf", &data).ok());
  const Status loaded = ndf::LoadNdfModel(*data, model);
  REQUIRE_MESSAGE(loaded.ok(), loaded.message);
  return true;
}

}  // namespace roam::test
