#include "training/backbone_loss.h"

#include <array>

#include "common/features/semantic_layout.h"

namespace actformer::training {
namespace {

namespace F = features;

// kSquared, per semantic channel: class shares, depth, centre, heading, size, visibility, bias.
constexpr std::array<float, F::kSemanticChannels> kChannelWeights = {8, 8, 8, 8, 2, 8, 8, 8, 1, 1, 1, 4, 4, 4, 1, 0.5f};

torch::Tensor squared_loss(const torch::Tensor& decoded, const torch::Tensor& target) {
  const torch::Tensor weights =
      torch::from_blob(const_cast<float*>(kChannelWeights.data()), {1, F::kSemanticChannels, 1, 1}, torch::kFloat32);
  const torch::Tensor objectness = target.narrow(1, F::kObjCar, F::kNumClasses).sum(1);
  return (((decoded - target).pow(2) * weights).sum(1) * (1 + kObjectPixelWeight * objectness)).mean();
}

torch::Tensor objectness_of(const torch::Tensor& semantic) { return semantic.narrow(1, F::kObjCar, F::kNumClasses).clamp_min(0).sum(1, true); }

// Per attribute channel (centre 3, heading 3, size 3, visibility 1): its unit and weight.
struct Attribute {
  int first, count;
  float unit, weight;
};
constexpr Attribute kAttributes[] = {
    {F::kCenterX, 3, F::kPositionScale, 1.f},  // metres
    {F::kHeadingX, 3, 1.f, 1.f},
    {F::kLength, 3, F::kSizeScale, 0.5f},  // metres
    {F::kVisibility, 1, 1.f, 1.f},
};

torch::Tensor attribute_loss(const torch::Tensor& decoded, const torch::Tensor& target, const torch::Tensor& o_t) {
  const torch::Tensor o_d = objectness_of(decoded).clamp_min(0.1);
  const torch::Tensor object = (o_t >= kObjectShare).to(torch::kFloat32) * o_t;
  torch::Tensor loss = torch::zeros_like(o_t);
  for (const Attribute& a : kAttributes) {
    const torch::Tensor d = decoded.narrow(1, a.first, a.count) / o_d;
    const torch::Tensor t = target.narrow(1, a.first, a.count) / o_t.clamp_min(1e-3);
    const torch::Tensor error = torch::nn::functional::huber_loss(
        d * a.unit, t * a.unit, torch::nn::functional::HuberLossFuncOptions().reduction(torch::kNone).delta(1.0));
    loss = loss + a.weight * error.sum(1, true);
  }
  return loss * object;
}

torch::Tensor fusion_units_loss(const torch::Tensor& decoded, const torch::Tensor& target) {
  const torch::Tensor o_t = target.narrow(1, F::kObjCar, F::kNumClasses).sum(1, true);
  const torch::Tensor shares = (decoded.narrow(1, F::kObjCar, F::kNumClasses) - target.narrow(1, F::kObjCar, F::kNumClasses)).pow(2).sum(1, true);
  const torch::Tensor depth_t = target.narrow(1, F::kSurfaceDepth, 1);
  const torch::Tensor depth = (decoded.narrow(1, F::kSurfaceDepth, 1) - depth_t).abs() / depth_t.clamp_min(1.f / F::kDepthScale);
  const torch::Tensor premultiplied = (decoded - target).pow(2).sum(1, true);
  const torch::Tensor per_pixel = kShareWeight * shares + kDepthWeight * depth + attribute_loss(decoded, target, o_t) +
                                  kPremultipliedWeight * premultiplied;
  return (per_pixel * (1 + kObjectPixelWeight * o_t)).mean();
}

}  // namespace

torch::Tensor backbone_loss(BackboneLoss loss, const torch::Tensor& decoded, const torch::Tensor& target) {
  return loss == BackboneLoss::kSquared ? squared_loss(decoded, target) : fusion_units_loss(decoded, target);
}

// The premultiplied centre channels [B, 3, h, w] in the camera frame.
torch::Tensor camera_frame_centres(const torch::Tensor& semantic, const torch::Tensor& rays) {
  const torch::Tensor centre = semantic.narrow(1, F::kCenterX, 3);
  if (!rays.defined()) return centre;
  const torch::Tensor z = centre.narrow(1, 2, 1);
  return torch::cat({centre.narrow(1, 0, 2) + z * rays, z}, 1);
}

CentreError centre_error(const torch::Tensor& decoded, const torch::Tensor& target, const torch::Tensor& rays) {
  const torch::Tensor o_t = target.narrow(1, F::kObjCar, F::kNumClasses).sum(1, true);
  const torch::Tensor o_d = objectness_of(decoded).clamp_min(0.05);
  const torch::Tensor d = camera_frame_centres(decoded, rays) / o_d * F::kPositionScale;
  const torch::Tensor t = camera_frame_centres(target, rays) / o_t.clamp_min(1e-3) * F::kPositionScale;
  const torch::Tensor ground = torch::stack({d.select(1, 0) - t.select(1, 0), d.select(1, 2) - t.select(1, 2)}, 1);
  const torch::Tensor distance = ground.pow(2).sum(1).sqrt();
  const torch::Tensor object = (o_t.squeeze(1) >= 0.5);
  return {distance.masked_select(object).sum().item<double>(), object.sum().item<double>()};
}

}  // namespace actformer::training
