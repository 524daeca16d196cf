#include "recording/run/camera_images.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recording/run/foxglove_geometry.h"

namespace actformer::recording {

Result<foxglove::CompressedImage> jpeg_image(const cv::Mat& bgr, const ImageEncoding& encoding, const std::string& frame_id,
                                             uint64_t stamp_ns) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return Status::invalid_argument(frame_id + ": the image is empty or not 8-bit BGR");
  if (encoding.max_width < 16 || encoding.quality < 1 || encoding.quality > 100) {
    return Status::invalid_argument("image encoding: width must be >= 16 and quality 1..100");
  }
  cv::Mat small = bgr;
  if (bgr.cols > encoding.max_width) {
    const double scale = static_cast<double>(encoding.max_width) / bgr.cols;
    cv::resize(bgr, small, {}, scale, scale, cv::INTER_AREA);
  }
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
