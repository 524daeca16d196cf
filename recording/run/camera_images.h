#pragma once
// A camera image as foxglove.CompressedImage: downscaled to at most
// max_width pixels wide (aspect kept; never enlarged), JPEG at `quality`
// (1..100), stamped, in the camera's optical frame. An empty or non-BGR
// image is an error.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "common/core/status.h"
#include "foxglove/CompressedImage.pb.h"

namespace actformer::recording {

struct ImageEncoding {
  int max_width = 240;  // 240 keeps a 5-car recording within 5% of the frame time on 2 cores (README)
  int quality = 75;
};

Result<foxglove::CompressedImage> jpeg_image(const cv::Mat& bgr, const ImageEncoding& encoding, const std::string& frame_id,
                                             uint64_t stamp_ns);

}  // namespace actformer::recording
