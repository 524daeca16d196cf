// jpeg_image's downscale (recording/run/camera_images.h) against OpenCV's
// area averaging straight to the target size, the oracle: same size, and
// within three grey levels (mean) once both went through the same JPEG
// encoding (measured from 800 x 450: 1.6 at 320 px, 2.6 at 200 px). A
// resize that skips pixels (nearest neighbour, at every stage) is off by
// 8.9 or more here, for the aliasing in the fence; without the fence it
// passed at 800 -> 320.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recording/run/camera_images.h"

namespace actformer::recording {
namespace {

// A smooth colour ramp with a few edges, what a rendered street looks
// like to a resize, and a band of pixel-fine stripes (a distant fence),
// where a resize that skips pixels instead of averaging them aliases.
cv::Mat scene(int cols, int rows) {
  cv::Mat bgr(rows, cols, CV_8UC3);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const bool fence = y > rows / 2 && y < rows * 3 / 4;
      const uchar red = fence ? static_cast<uchar>((x + y) % 3 == 0 ? 255 : 0) : static_cast<uchar>((x / 40 + y / 40) % 2 ? 200 : 60);
      bgr.at<cv::Vec3b>(y, x) = {static_cast<uchar>(255 * x / cols), static_cast<uchar>(255 * y / rows), red};
    }
  }
  return bgr;
}

cv::Mat decoded(const foxglove::CompressedImage& image) {
  const std::string& jpeg = image.data();
  return cv::imdecode(std::vector<uint8_t>(jpeg.begin(), jpeg.end()), cv::IMREAD_COLOR);
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3;
}

void expect_like_area_averaging(int cols, int rows, int max_width) {
  const cv::Mat image = scene(cols, rows);
  auto ours = jpeg_image(image, ImageEncoding{max_width, 95}, "cam", 1);
  ASSERT_TRUE(ours.is_ok()) << ours.status().message();
  const cv::Mat got = decoded(*ours);
  ASSERT_EQ(got.cols, max_width) << cols << " x " << rows;
  ASSERT_NEAR(got.rows, rows * max_width / static_cast<double>(cols), 1.0) << cols << " x " << rows;
  cv::Mat oracle;
  cv::resize(image, oracle, got.size(), 0, 0, cv::INTER_AREA);
  std::vector<uint8_t> oracle_jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", oracle, oracle_jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  EXPECT_LT(mean_abs_difference(got, cv::imdecode(oracle_jpeg, cv::IMREAD_COLOR)), 3.0) << cols << " x " << rows << " -> " << max_width;
}

TEST(CameraImages, DownscalesLikeAreaAveragingAtWholeAndFractionalFactors) {
  expect_like_area_averaging(800, 450, 320);   // halved, then 0.8 bilinear
  expect_like_area_averaging(1600, 900, 320);  // halved twice, then 0.8 bilinear
  expect_like_area_averaging(800, 450, 200);   // halved (225 is odd), then 2x bilinear
  expect_like_area_averaging(1600, 900, 200);  // halved twice, then 2x bilinear
  expect_like_area_averaging(1200, 674, 200);  // halved (337 is odd), then 3x by area
  expect_like_area_averaging(803, 451, 320);   // odd sides: area averaging alone
  expect_like_area_averaging(400, 225, 320);   // bilinear alone
  expect_like_area_averaging(1000, 563, 333);
}

TEST(CameraImages, NeverEnlargesAndRefusesWhatIsNotAnImage) {
  auto same = jpeg_image(scene(200, 100), ImageEncoding{320, 75}, "cam", 1);
  ASSERT_TRUE(same.is_ok());
  EXPECT_EQ(decoded(*same).cols, 200);
  EXPECT_FALSE(jpeg_image(cv::Mat(), ImageEncoding{}, "cam", 1).is_ok());
  EXPECT_FALSE(jpeg_image(cv::Mat(10, 10, CV_32F), ImageEncoding{}, "cam", 1).is_ok());
  EXPECT_FALSE(jpeg_image(scene(64, 36), ImageEncoding{8, 75}, "cam", 1).is_ok());
}

}  // namespace
}  // namespace actformer::recording
