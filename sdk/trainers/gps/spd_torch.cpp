#include "gps/spd_torch.h"

namespace roam::train {
namespace {

torch::Tensor Vec3Rows(std::span<const math::Vec3> v) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(v.size()), 3});
  auto a = t.accessor<float, 2>();
  for (size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) a[i][k] = v[i][k];
  }
  return t;
}

// Rodrigues: (J, 3) rotation vectors -> (J, 3, 3) matrices, smooth at zero angle.
torch::Tensor RotationMatrices(const torch::Tensor& v) {
  const torch::Tensor theta2 = (v * v).sum(-1, true).clamp_min(1e-12);
  const torch::Tensor theta = theta2.sqrt();
  const torch::Tensor x = v.select(1, 0), y = v.select(1, 1), z = v.select(1, 2), zero = torch::zeros_like(x);
  const torch::Tensor k = torch::stack({zero, -z, y, z, zero, -x, -y, x, zero}, -1).view({-1, 3, 3});
  const torch::Tensor a = (torch::sin(theta) / theta).unsqueeze(-1), b = ((1 - torch::cos(theta)) / theta2).unsqueeze(-1);
  return torch::eye(3).unsqueeze(0) + a * k + b * torch::matmul(k, k);
}

}  // namespace

TorchSpdEnergy::TorchSpdEnergy(NdfNet net, const ndf::ObjectLatent& latent, const gps::PreparedReference& reference) : net_(std::move(net)) {
  const int64_t k = latent.z.rows();
  latent_ = torch::from_blob(const_cast<float*>(latent.z.data()), {1, k, 3}, torch::kFloat32).clone();
  centre_ = torch::tensor({latent.norm.centre.x(), latent.norm.centre.y(), latent.norm.centre.z()});
  scale_ = latent.norm.scale;
  const int64_t q = static_cast<int64_t>(reference.queries.size());
  reference_ = torch::from_blob(const_cast<float*>(reference.descriptors.data()), {1, q, static_cast<int64_t>(reference.descriptors.size()) / q},
                                torch::kFloat32).clone();
  std::vector<math::Vec3> offsets;
  std::vector<int64_t> joints;
  for (const gps::SpdQuery& s : reference.queries) offsets.push_back(s.offset), joints.push_back(s.joint);
  query_offsets_ = Vec3Rows(offsets);
  query_joints_ = torch::tensor(joints);
  const Skeleton& skeleton = CanonicalSkeleton();
  rest_offsets_ = Vec3Rows(skeleton.rest_offsets);
  parents_ = skeleton.parents;
  canonical_reference_ = Vec3Rows(reference.priors.canonical_reference);
  lower_ = Vec3Rows(reference.priors.limits.lower).slice(0, 1);
  upper_ = Vec3Rows(reference.priors.limits.upper).slice(0, 1);
}

torch::Tensor TorchSpdEnergy::Evaluate(const torch::Tensor& translation, const torch::Tensor& rotations, const gps::SpdWeights& weights) {
  const torch::Tensor local = RotationMatrices(rotations);
  // Forward kinematics, joint by joint (parents come first), once with the root and once
  // without (E_r's canonical pose).
  auto fk = [&](bool with_root, std::vector<torch::Tensor>* world, std::vector<torch::Tensor>* positions) {
    for (size_t j = 0; j < parents_.size(); ++j) {
      const int p = parents_[j];
      if (p < 0) {
        world->push_back(with_root ? local[0] : torch::eye(3));
        positions->push_back(with_root ? translation : torch::zeros({3}));
      } else {
        world->push_back(torch::matmul((*world)[p], local[j]));
        positions->push_back((*positions)[p] + torch::matmul((*world)[p], rest_offsets_[j]));
      }
    }
  };
  std::vector<torch::Tensor> world, positions;
  fk(true, &world, &positions);
  const torch::Tensor w = torch::stack(world), p = torch::stack(positions);  // (J, 3, 3), (J, 3)
  const torch::Tensor queries = p.index_select(0, query_joints_) +
                                torch::matmul(w.index_select(0, query_joints_), query_offsets_.unsqueeze(-1)).squeeze(-1);
  torch::Tensor descriptor;
  net_->Decode(latent_, ((queries - centre_) / scale_).unsqueeze(0), &descriptor);
  // E_d: uniform group weights here (the final stage's), so the weighted mean is the mean.
  torch::Tensor energy = (descriptor - reference_).abs().sum(-1).mean();
  energy = energy + weights.floor * torch::clamp_max(p.select(1, 1) - weights.floor_height, 0.0).pow(2).sum();
  const torch::Tensor r = rotations.slice(0, 1);
  energy = energy + weights.angle_limits * (torch::relu(r - upper_).pow(2) + torch::relu(lower_ - r).pow(2)).sum();
  if (weights.pose_prior > 0.0f) {
    std::vector<torch::Tensor> cw, cp;
    fk(false, &cw, &cp);
    energy = energy + weights.pose_prior * (torch::stack(cp) - canonical_reference_).pow(2).sum();
  }
  return energy;
}

TorchSpdOptimizer::TorchSpdOptimizer(TorchSpdEnergy* energy, const gps::SpdPose& start) : energy_(energy) {
  translation_ = torch::tensor({start.root_translation.x(), start.root_translation.y(), start.root_translation.z()}).requires_grad_(true);
  rotations_ = torch::empty({kCanonicalJointCount, 3});
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    for (int a = 0; a < 3; ++a) rotations_[j][a] = start.rotations[j][a];
  }
  rotations_.requires_grad_(true);
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(std::vector<torch::Tensor>{translation_}, std::make_unique<torch::optim::AdamOptions>(0.01));
  groups.emplace_back(std::vector<torch::Tensor>{rotations_}, std::make_unique<torch::optim::AdamOptions>(0.01));
  adam_ = std::make_unique<torch::optim::Adam>(groups, torch::optim::AdamOptions(0.01));
}

float TorchSpdOptimizer::Step(const gps::SpdWeights& weights) {
  adam_->zero_grad();
  torch::Tensor e = energy_->Evaluate(translation_, rotations_, weights);
  e.backward();
  adam_->step();
  return e.item<float>();
}

}  // namespace roam::train
