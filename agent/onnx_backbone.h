#pragma once
// A backbone that runs an ONNX network through OpenCV's dnn module on each
// camera's RGB image. Input: 1 x 3 x H x W, RGB, scaled to [0, 1]. Output:
// 1 x C x ceil(H / stride) x ceil(W / stride), served as is (no embedding).

#include <opencv2/dnn.hpp>

#include "agent/backbone.h"

namespace actformer::agent {

class OnnxBackbone final : public Backbone {
 public:
  // Fails if the file cannot be read as an ONNX network.
  static Result<std::unique_ptr<OnnxBackbone>> load(const std::string& path, int stride);
  Result<std::vector<CameraFeatures>> run(const BackboneInput& input) override;
  int stride() const override { return stride_; }
  // Known after the first run; 0 before.
  int served_channels() const override { return channels_; }

 private:
  OnnxBackbone(cv::dnn::Net net, int stride) : net_(std::move(net)), stride_(stride) {}
  cv::dnn::Net net_;
  int stride_;
  int channels_ = 0;
};

}  // namespace actformer::agent
