#include "common/vehicle/onnx_backbone.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/sampling/pillar_samples.h"

namespace actformer::vehicle {
namespace {

Result<cv::dnn::Net> checked(cv::dnn::Net net, const std::string& source) {
  if (net.empty()) return Status::invalid_argument(source + ": not an ONNX network");
  return net;
}

// The image the network sees: `bgr` itself, or resized to `width` (aspect kept).
cv::Mat network_input(const cv::Mat& bgr, int width) {
  if (width <= 0 || width == bgr.cols) return bgr;
  const int height = std::max(1, static_cast<int>(std::lround(double(bgr.rows) * width / bgr.cols)));
  cv::Mat resized;
  cv::resize(bgr, resized, cv::Size(width, height), 0, 0, width < bgr.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

// Channel c of a 1 x C x h x w blob, resampled (bilinear, pixel centres) to out_h x out_w.
cv::Mat channel_plane(const cv::Mat& blob, int c, int out_h, int out_w) {
  const int h = blob.size[2], w = blob.size[3];
  const cv::Mat plane(h, w, CV_32F, const_cast<float*>(blob.ptr<float>()) + static_cast<std::size_t>(c) * h * w);
  if (h == out_h && w == out_w) return plane;
  cv::Mat resized;
  cv::resize(plane, resized, cv::Size(out_w, out_h), 0, 0, cv::INTER_LINEAR);
  return resized;
}

bool same_calibration(const geometry::PinholeCamera& a, const geometry::PinholeCamera& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.vehicle_T_camera == b.vehicle_T_camera;
}

}  // namespace

OnnxBackbone::Shape OnnxBackbone::shape_of(const features::FeatureModel& model) {
  return {model.stride(), model.channels(), model.config.network_input_width(),
          NetworkGeometry{model.config.network_input_rays(), model.config.network_input_ground_depth()}, model.projection};
}

Result<std::unique_ptr<OnnxBackbone>> OnnxBackbone::load(const std::string& path, int stride) {
  if (stride <= 0) return Status::invalid_argument("stride must be positive");
  try {
    auto net = checked(cv::dnn::readNetFromONNX(path), path);
    if (!net.is_ok()) return net.status();
    return std::unique_ptr<OnnxBackbone>(new OnnxBackbone(std::move(net).value(), Shape{stride, 0, 0, {}, nullptr}));
  } catch (const cv::Exception& e) {
    return Status::invalid_argument(path + ": " + e.what());
  }
}

Result<std::unique_ptr<OnnxBackbone>> OnnxBackbone::load(const std::string& path, const features::FeatureModel& model) {
  auto backbone = load(path, model.stride());
  if (backbone.is_ok()) (*backbone)->shape_ = shape_of(model);
  return backbone;
}

Result<std::unique_ptr<OnnxBackbone>> OnnxBackbone::from_bytes(const std::string& bytes, const features::FeatureModel& model,
                                                               const std::string& source) {
  try {
    auto net = checked(cv::dnn::readNetFromONNX(bytes.data(), bytes.size()), source);
    if (!net.is_ok()) return net.status();
    return std::unique_ptr<OnnxBackbone>(new OnnxBackbone(std::move(net).value(), shape_of(model)));
  } catch (const cv::Exception& e) {
    return Status::invalid_argument(source + ": " + e.what());
  }
}

// 1 x 3 x h x w RGB in [0, 1], then the geometry planes if asked.
const cv::Mat& OnnxBackbone::input_blob(const cv::Mat& image, const CameraImage& view) {
  const NetworkGeometry geometry = shape_.geometry;
  if (geometry.planes() == 0) {
    cv::dnn::blobFromImage(image, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true);
    return blob_;
  }
  cv::dnn::blobFromImage(image, rgb_, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true);
  const int sizes[] = {1, 3 + geometry.planes(), image.rows, image.cols};
  blob_.create(4, sizes, CV_32F);
  const std::size_t plane = static_cast<std::size_t>(image.rows) * image.cols;
  std::copy(rgb_.ptr<float>(), rgb_.ptr<float>() + 3 * plane, blob_.ptr<float>());
  Planes& cached = planes_[view.camera_id];
  if (cached.width != image.cols || cached.height != image.rows || !same_calibration(cached.camera, view.camera)) {
    cached = {view.camera, image.cols, image.rows, network_geometry(view.camera, image.cols, image.rows, geometry)};
  }
  std::copy(cached.values.begin(), cached.values.end(), blob_.ptr<float>() + 3 * plane);
  return blob_;
}

Result<CameraFeatures> OnnxBackbone::run_camera(const CameraImage& view) {
  const int stride = shape_.stride;
  const sampling::FeatureGridShape grid = sampling::feature_grid_for(view.camera.width, view.camera.height, stride);
  if (view.bgr.type() != CV_8UC3 || view.bgr.cols != view.camera.width || view.bgr.rows != view.camera.height) {
    return Status::invalid_argument("camera " + std::to_string(view.camera_id) + ": image is not 8-bit BGR of the camera's size");
  }
  const cv::Mat input = network_input(view.bgr, shape_.input_width);
  cv::Mat result;
  try {
    net_.setInput(input_blob(input, view));
    result = net_.forward();
  } catch (const cv::Exception& e) {
    return Status::invalid_argument(std::string("ONNX forward failed: ") + e.what());
  }
  const sampling::FeatureGridShape expected = sampling::feature_grid_for(input.cols, input.rows, stride);
  if (result.dims != 4 || result.size[0] != 1 || result.size[2] != expected.height || result.size[3] != expected.width) {
    return Status::invalid_argument("ONNX output must be 1 x C x " + std::to_string(expected.height) + " x " +
                                    std::to_string(expected.width) + " for stride " + std::to_string(stride));
  }
  const int c = result.size[1];
  if (shape_.channels > 0 && c != shape_.channels) {
    return Status::invalid_argument("ONNX output has " + std::to_string(c) + " channels, the feature model " + std::to_string(shape_.channels));
  }
  CameraFeatures cam;
  cam.camera_id = view.camera_id;
  cam.name = view.name;
  cam.camera = view.camera;
  cam.stride = stride;
  cam.map = sampling::FeatureMap(c, grid.height, grid.width);
  cam.map_projection = shape_.projection;
  for (int ch = 0; ch < c; ++ch) {
    const cv::Mat plane = channel_plane(result, ch, grid.height, grid.width);
    for (int y = 0; y < grid.height; ++y) {
      const float* row = plane.ptr<float>(y);
      for (int x = 0; x < grid.width; ++x) cam.map.pixel(x, y)[ch] = row[x];
    }
  }
  return cam;
}

Result<std::vector<CameraFeatures>> OnnxBackbone::run(const CameraFrame& frame) {
  std::vector<CameraFeatures> out;
  out.reserve(frame.cameras.size());
  for (const CameraImage& view : frame.cameras) {
    auto cam = run_camera(view);
    if (!cam.is_ok()) return cam.status();
    out.push_back(std::move(cam).value());
  }
  return out;
}

}  // namespace actformer::vehicle
