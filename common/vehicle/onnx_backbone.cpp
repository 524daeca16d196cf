#include "common/vehicle/onnx_backbone.h"

#include "common/sampling/pillar_samples.h"

namespace actformer::vehicle {

Result<std::unique_ptr<OnnxBackbone>> OnnxBackbone::load(const std::string& path, int stride) {
  if (stride <= 0) return Status::invalid_argument("stride must be positive");
  try {
    cv::dnn::Net net = cv::dnn::readNetFromONNX(path);
    if (net.empty()) return Status::invalid_argument(path + ": not an ONNX network");
    return std::unique_ptr<OnnxBackbone>(new OnnxBackbone(std::move(net), stride));
  } catch (const cv::Exception& e) {
    return Status::invalid_argument(path + ": " + e.what());
  }
}

Result<std::vector<CameraFeatures>> OnnxBackbone::run(const CameraFrame& frame) {
  std::vector<CameraFeatures> out;
  for (const CameraImage& view : frame.cameras) {
    const sampling::FeatureGridShape shape = sampling::feature_grid_for(view.camera.width, view.camera.height, stride_);
    cv::Mat result;
    try {
      net_.setInput(cv::dnn::blobFromImage(view.bgr, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true));
      result = net_.forward();
    } catch (const cv::Exception& e) {
      return Status::invalid_argument(std::string("ONNX forward failed: ") + e.what());
    }
    if (result.dims != 4 || result.size[0] != 1 || result.size[2] != shape.height || result.size[3] != shape.width) {
      return Status::invalid_argument("ONNX output must be 1 x C x " + std::to_string(shape.height) + " x " +
                                      std::to_string(shape.width) + " for stride " + std::to_string(stride_));
    }
    const int c = result.size[1];
    CameraFeatures cam;
    cam.camera_id = view.camera_id;
    cam.name = view.name;
    cam.camera = view.camera;
    cam.stride = stride_;
    cam.map = sampling::FeatureMap(c, shape.height, shape.width);
    const float* chw = result.ptr<float>();
    for (int ch = 0; ch < c; ++ch) {
      for (int y = 0; y < shape.height; ++y) {
        for (int x = 0; x < shape.width; ++x) cam.map.pixel(x, y)[ch] = chw[(static_cast<std::size_t>(ch) * shape.height + y) * shape.width + x];
      }
    }
    out.push_back(std::move(cam));
  }
  return out;
}

}  // namespace actformer::vehicle
