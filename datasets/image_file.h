#pragma once
// Reading and writing one camera image file, as datasets store them (JPEG
// or PNG, 8-bit colour). A read that does not decode, or decodes to another
// size than the dataset says, is an error naming the file and `field`.

#include <string>

#include <opencv2/core.hpp>

#include "common/core/status.h"

namespace actformer::datasets {

// The image at `path` as CV_8UC3 BGR; `width` x `height` unless either is 0 (any size).
Result<cv::Mat> read_camera_image(const std::string& path, int width, int height, const std::string& field);

enum class ImageEncoding { kJpeg, kPng };
const char* extension_of(ImageEncoding encoding);  // "jpg", "png"
// Writes a CV_8UC3 image (JPEG at quality 95, or lossless PNG), creating the folders.
Status write_camera_image(const std::string& path, const cv::Mat& bgr, ImageEncoding encoding);

}  // namespace actformer::datasets
