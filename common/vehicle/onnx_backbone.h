#pragma once
// A backbone that runs an ONNX network through OpenCV's dnn module on each
// camera's RGB image. Input: 1 x 3 x H x W, RGB, scaled to [0, 1]. Output:
// 1 x C x ceil(H / stride) x ceil(W / stride), served as is (no embedding).

#include <opencv2/dnn.hpp>

#include "common/vehicle/backbone.h"

namespace actformer::vehicle {

class OnnxBackbone final : public Backbone {
 public:
  // Fails if the file cannot be read as an ONNX network.
  static Result<std::unique_ptr<OnnxBackbone>> load(const std::string& path, int stride);
  Result<std::vector<CameraFeatures>> run(const CameraFrame& frame) override;

 private:
  OnnxBackbone(cv::dnn::Net net, int stride) : net_(std::move(net)), stride_(stride) {}
  cv::dnn::Net net_;
  int stride_;
};

}  // namespace actformer::vehicle
