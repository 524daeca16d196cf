#pragma once
// The image backbone's training losses (BackboneLoss), per feature pixel
// of decoded D f against the teacher's 16 semantic channels.
//
// kSquared (the shipped network's): sum_c w_c (decoded_c - target_c)^2 on
// the channels in their wire scale (depth / 50, centre / 50), with fixed
// weights per channel (class shares and object attributes count more than
// the near-constant bias).
//
// kFusionUnits: the error in the units and the form the fusion reads
// (ego/psa_fusion.h decodes an attribute as channel / objectness, with
// objectness the sum of the clamped decoded class shares). Under kSquared a
// 5 m centre error costs less than a 0.1 class-share error, and the ratio
// drifts with every objectness error. Four parts:
//   shares:     kShareWeight * sum over classes (decoded - target)^2
//   depth:      kDepthWeight * |decoded - target| / max(target, 1 m)
//   attributes: on pixels whose target objectness o_t >= kObjectShare,
//                 o_t * sum_a w_a huber(u_a (decoded_a / o_d - target_a / o_t))
//               with o_d the decoded objectness (at least 0.1) and u_a the
//               channel's unit (metres for centre and size);
//   premultiplied: kPremultipliedWeight * sum over all 16 channels of the
//               squared error, which keeps empty pixels' attributes at 0.
//
// Under both, a pixel counts (1 + kObjectPixelWeight * o_t): objects are a
// few percent of an image.

#include <torch/torch.h>

namespace actformer::training {

inline constexpr float kShareWeight = 4.f;
inline constexpr float kDepthWeight = 2.f;
inline constexpr float kPremultipliedWeight = 1.f;
inline constexpr float kObjectShare = 0.3f;
inline constexpr float kObjectPixelWeight = 4.f;

enum class BackboneLoss { kSquared, kFusionUnits };

// decoded, target: [B, 16, h, w] (features/semantic_layout.h). Returns the mean loss per pixel (a scalar).
torch::Tensor backbone_loss(BackboneLoss loss, const torch::Tensor& decoded, const torch::Tensor& target);

// Mean distance (metres, ground plane of the camera: x and z) between the
// decoded and the target object centre, over pixels with target objectness
// >= 0.5, decoded as the fusion does; and how many such pixels there were.
// `rays` ([B, 2, h, w], each pixel's (x / z, y / z)) given: both are in
// OBJECT_FRAME_RAY (common/features/object_frame.h), brought back to the
// camera frame first.
struct CentreError {
  double metres_sum = 0;
  double pixels = 0;
};
CentreError centre_error(const torch::Tensor& decoded, const torch::Tensor& target, const torch::Tensor& rays = {});

}  // namespace actformer::training
