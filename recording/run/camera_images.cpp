#include "recording/run/camera_images.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recording/run/foxglove_geometry.h"

namespace actformer::recording {
namespace {

// At most max_width wide, aspect kept, by area averaging. Where the image
// divides by a whole factor, OpenCV's fast path for it goes first and
// bilinear does the rest (below 2x, where it does not alias): five times
// cheaper than area averaging by a fractional factor, and within a grey
// level of it (tests/recording/camera_images_test.cc).
cv::Mat downscaled(const cv::Mat& bgr, int max_width) {
  if (bgr.cols <= max_width) return bgr;
  const double scale = static_cast<double>(max_width) / bgr.cols;
  const cv::Size target(max_width, std::max(1, static_cast<int>(std::lround(bgr.rows * scale))));
  const int factor = bgr.cols / max_width;
  cv::Mat out;
  if (factor < 2 || bgr.cols % factor != 0 || bgr.rows % factor != 0) {
    cv::resize(bgr, out, target, 0, 0, factor < 2 ? cv::INTER_LINEAR : cv::INTER_AREA);
    return out;
  }
  cv::Mat whole_factor;
  cv::resize(bgr, whole_factor, {bgr.cols / factor, bgr.rows / factor}, 0, 0, cv::INTER_AREA);
  if (whole_factor.cols == max_width) return whole_factor;
  cv::resize(whole_factor, out, target, 0, 0, cv::INTER_LINEAR);
  return out;
}

}  // namespace

Result<foxglove::CompressedImage> jpeg_image(const cv::Mat& bgr, const ImageEncoding& encoding, const std::string& frame_id,
                                             uint64_t stamp_ns) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return Status::invalid_argument(frame_id + ": the image is empty or not 8-bit BGR");
  if (encoding.max_width < 16 || encoding.quality < 1 || encoding.quality > 100) {
    return Status::invalid_argument("image encoding: width must be >= 16 and quality 1..100");
  }
  const cv::Mat small = downscaled(bgr, encoding.max_width);
  std::vector<uint8_t> jpeg;
  if (!cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, encoding.quality})) {
    return Status::io(frame_id + ": JPEG encoding failed");
  }
  foxglove::CompressedImage image;
  set_timestamp(stamp_ns, *image.mutable_timestamp());
  image.set_frame_id(frame_id);
  image.set_format("jpeg");
  image.set_data(jpeg.data(), jpeg.size());
  return image;
}

}  // namespace actformer::recording
