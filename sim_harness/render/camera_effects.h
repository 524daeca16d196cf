#pragma once
// The sensor's effects on one camera image: blur at range, then additive
// sensor noise. Applied only to images handed out as camera images
// (VehicleRenderer::render_camera_images, SimulatedCameras::grab), never to
// the buffers the simulated backbone reads.
//
// Contract of apply_camera_effects(appearance, stream, depth, bgr):
// - bgr is CV_8UC3 and depth CV_32F of the same size (the renderer's
//   buffers); only bgr is changed, in place; depth is read only.
// - range blur: bgr is blended towards one Gaussian-blurred copy of itself
//   (sigma appearance.blur_sigma_px) with weight
//   blur_max_weight * clamp((depth - blur_start_m) / (blur_full_m - blur_start_m), 0, 1);
//   pixels nearer than blur_start_m get weight 0 (only noise changes them);
//   the sky (depth +inf) gets the full weight.
// - noise: per channel, noise_sigma times a standard normal clipped to
//   +-kNoiseClipSigmas, rounded to grey levels and added with 0..255
//   saturation: a pixel nearer than blur_start_m moves by at most
//   noise_bound(appearance); a farther one by at most noise_bound + 1.5
//   from its blend (the blend weight is quantized to 1/128).
// - cost: one GaussianBlur (5 x 5) of the band of rows holding far pixels and
//   two integer passes: about 0.4-0.8 ms for 800 x 450, 0.1-0.2 ms for 400 x 225.
// - deterministic: the same (appearance.seed, stream, inputs) give the same
//   bytes; draws come from sim::Rng(appearance.seed, stream). Use
//   camera_image_stream for the stream of a vehicle's camera at a frame.
// - thread-safe (scratch buffers are per thread).

#include <cstdint>

#include <opencv2/core.hpp>

#include "sim_harness/render/appearance.h"

namespace actformer::sim {

inline constexpr double kNoiseClipSigmas = 3.5;

// The noise stream of camera `camera_id` of vehicle `vehicle_id` at `frame_id`.
uint64_t camera_image_stream(uint32_t vehicle_id, uint64_t frame_id, uint32_t camera_id);

// The largest noise a pixel channel gets, in grey levels.
inline int noise_bound(const SceneAppearance& appearance) {
  return static_cast<int>(kNoiseClipSigmas * appearance.noise_sigma + 0.5);
}

void apply_camera_effects(const SceneAppearance& appearance, uint64_t stream, const cv::Mat& depth, cv::Mat& bgr);

}  // namespace actformer::sim
