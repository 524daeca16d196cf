#include "recording/run/camera_images.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recording/run/foxglove_geometry.h"

namespace actformer::recording {
namespace {

// At most max_width wide, aspect kept, by area averaging. OpenCV's fast
// path is for whole factors that divide both sides; its general area
// averaging is four to ten times dearer (800 x 450 to 200 px: 0.85 ms).
// So while the image stays at least twice the target and its sides are
// even, it is halved by area; bilinear does the rest where that is at most
// 2x (at 2x it is the same 2 x 2 box), and general area averaging only
// where more is left (odd sides). Within three grey levels of area
// averaging straight to the size (tests/recording/camera_images_test.cc).
cv::Mat downscaled(const cv::Mat& bgr, int max_width) {
  if (bgr.cols <= max_width) return bgr;
  const double scale = static_cast<double>(max_width) / bgr.cols;
  const cv::Size target(max_width, std::max(1, static_cast<int>(std::lround(bgr.rows * scale))));
  cv::Mat image = bgr;
  while (image.cols >= 2 * max_width && image.cols % 2 == 0 && image.rows % 2 == 0) {
    cv::Mat half;
    cv::resize(image, half, {image.cols / 2, image.rows / 2}, 0, 0, cv::INTER_AREA);
    image = half;
  }
  if (image.size() == target) return image;
  cv::Mat out;
  cv::resize(image, out, target, 0, 0, image.cols > 2 * max_width ? cv::INTER_AREA : cv::INTER_LINEAR);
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
