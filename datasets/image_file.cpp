#include "datasets/image_file.h"

#include <filesystem>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

namespace actformer::datasets {

Result<cv::Mat> read_camera_image(const std::string& path, int width, int height, const std::string& field) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return Status::not_found(field + ": no image file " + path);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Status::io(field + ": cannot decode " + path + ": " + e.what());
  }
  if (image.empty()) return Status::io(field + ": cannot decode " + path + " as an image");
  if ((width > 0 && image.cols != width) || (height > 0 && image.rows != height)) {
    return Status::invalid_argument(field + ": " + path + " is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                                    ", the dataset says " + std::to_string(width) + " x " + std::to_string(height));
  }
  return image;
}

const char* extension_of(ImageEncoding encoding) { return encoding == ImageEncoding::kPng ? "png" : "jpg"; }

Status write_camera_image(const std::string& path, const cv::Mat& bgr, ImageEncoding encoding) {
  std::error_code error;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), error);
  if (error) return Status::io("cannot create the folder of " + path + ": " + error.message());
  const std::vector<int> params = encoding == ImageEncoding::kJpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95} : std::vector<int>{};
  bool written = false;
  try {
    written = cv::imwrite(path, bgr, params);
  } catch (const cv::Exception& e) {
    return Status::io("cannot write " + path + ": " + e.what());
  }
  if (!written) return Status::io("cannot write " + path);
  return Status::ok();
}

}  // namespace actformer::datasets
