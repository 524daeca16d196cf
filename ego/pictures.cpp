#include "ego/pictures.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace actformer::ego {
namespace {

constexpr int kPixelsPerCell = 12;

// Cell (h, w) -> image with ego x up and ego y to the left: row from x, column from y.
cv::Mat to_picture(const cv::Mat& cells_hw) {
  cv::Mat rotated;
  cv::rotate(cells_hw, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);  // w (x) up
  cv::flip(rotated, rotated, 1);                                  // y to the left
  cv::Mat big;
  cv::resize(rotated, big, {}, kPixelsPerCell, kPixelsPerCell, cv::INTER_NEAREST);
  return big;
}

cv::Point2f to_pixel(const geometry::BevGridSpec& g, float x, float y, int size) {
  const float col = static_cast<float>((g.y_max - y) / (g.y_max - g.y_min) * size);
  const float row = static_cast<float>((g.x_max - x) / (g.x_max - g.x_min) * size);
  return {col, row};
}

void draw_box(cv::Mat& image, const geometry::BevGridSpec& g, const BevBox& b, const cv::Scalar& color) {
  const float c = std::cos(b.yaw), s = std::sin(b.yaw);
  std::vector<cv::Point> corners;
  for (const auto& [dl, dw] : {std::pair{0.5f, 0.5f}, {0.5f, -0.5f}, {-0.5f, -0.5f}, {-0.5f, 0.5f}}) {
    const float x = b.center.x() + c * dl * b.size.x() - s * dw * b.size.y();
    const float y = b.center.y() + s * dl * b.size.x() + c * dw * b.size.y();
    corners.push_back(to_pixel(g, x, y, image.rows));
  }
  cv::polylines(image, corners, true, color, 2, cv::LINE_AA);
}

}  // namespace

bool write_interest_map(const std::string& path, const geometry::BevGridSpec& grid,
                        const std::vector<const CameraSelection*>& cameras) {
  cv::Mat scores(grid.rows, grid.cols, CV_32F, cv::Scalar(0));
  for (const CameraSelection* sel : cameras) {
    for (std::size_t i = 0; i < sel->hits.cells.size(); ++i) {
      float& v = scores.at<float>(static_cast<int>(sel->hits.cells[i] / grid.cols), static_cast<int>(sel->hits.cells[i] % grid.cols));
      v = std::max(v, sel->scores[i]);
    }
  }
  cv::Mat bytes;
  scores.convertTo(bytes, CV_8U, 255.0);
  cv::Mat colored;
  cv::applyColorMap(to_picture(bytes), colored, cv::COLORMAP_VIRIDIS);
  cv::putText(colored, "interest I (viridis 0..1), agent " + std::to_string(cameras.front()->camera.agent_id), {8, 22},
              cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return cv::imwrite(path, colored);
}

bool write_fused_bev(const std::string& path, const geometry::BevGridSpec& grid, const std::vector<FusedCell>& fused,
                     const std::vector<BevBox>& boxes, const std::vector<GroundTruthBox>& truth) {
  cv::Mat objectness(grid.rows, grid.cols, CV_8U, cv::Scalar(0));
  for (int q = 0; q < grid.num_cells(); ++q) {
    objectness.at<uint8_t>(q / grid.cols, q % grid.cols) =
        cv::saturate_cast<uint8_t>(40 + 215 * std::min(1.f, fused[q].total_objectness()) * (fused[q].weight > 0));
  }
  cv::Mat picture;
  cv::cvtColor(to_picture(objectness), picture, cv::COLOR_GRAY2BGR);
  for (const GroundTruthBox& g : truth) draw_box(picture, grid, g.box, g.visible ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 110, 0));
  for (const BevBox& b : boxes) draw_box(picture, grid, b, cv::Scalar(0, 0, 255));
  cv::circle(picture, to_pixel(grid, 0, 0, picture.rows), 5, cv::Scalar(255, 128, 0), -1);
  cv::putText(picture, "fused BEV: red detections, green truth (dark: unseen)", {8, 22},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return cv::imwrite(path, picture);
}

}  // namespace actformer::ego
