#pragma once
// A backbone that runs an ONNX network through OpenCV's dnn module on each
// camera's RGB image. Input: 1 x 3 x H x W, RGB, scaled to [0, 1]. Output:
// 1 x C x ceil(H / stride) x ceil(W / stride), served as is (no embedding).
//
// With a feature model (load(..., model)): the output must have the model's
// channels; the model's projection is offered for the projected codec; and
// if the model names a network_input_width, an image of another width is
// resized to it (aspect kept) and the network's map resampled bilinearly to
// the image's own ceil(H / stride) x ceil(W / stride) grid, so the network
// always sees the scale it was trained at; and if the model says
// network_input_rays or network_input_ground_depth, the input has the
// geometry planes of network_geometry.h after RGB.

#include <map>
#include <memory>
#include <string>

#include <opencv2/dnn.hpp>

#include "common/features/feature_model.h"
#include "common/vehicle/backbone.h"
#include "common/vehicle/network_geometry.h"

namespace actformer::vehicle {

class OnnxBackbone final : public Backbone {
 public:
  // Fails if the file cannot be read as an ONNX network.
  static Result<std::unique_ptr<OnnxBackbone>> load(const std::string& path, int stride);
  static Result<std::unique_ptr<OnnxBackbone>> load(const std::string& path, const features::FeatureModel& model);
  // The network from its bytes; `source` names them in errors.
  static Result<std::unique_ptr<OnnxBackbone>> from_bytes(const std::string& bytes, const features::FeatureModel& model,
                                                          const std::string& source);
  Result<std::vector<CameraFeatures>> run(const CameraFrame& frame) override;

 private:
  struct Shape {
    int stride = 8;
    int channels = 0;     // 0: any
    int input_width = 0;  // 0: images as they are
    NetworkGeometry geometry;  // the planes after RGB
    std::shared_ptr<const Eigen::MatrixXf> projection;
  };
  static Shape shape_of(const features::FeatureModel& model);
  OnnxBackbone(cv::dnn::Net net, Shape shape) : net_(std::move(net)), shape_(std::move(shape)) {}
  Result<CameraFeatures> run_camera(const CameraImage& view);

  // The input blob of `image` (network-sized) from `camera`, in blob_; the
  // geometry planes are computed once per camera calibration and size.
  const cv::Mat& input_blob(const cv::Mat& image, const CameraImage& view);

  struct Planes {
    geometry::PinholeCamera camera;
    int width = 0, height = 0;
    std::vector<float> values;
  };

  cv::dnn::Net net_;
  Shape shape_;
  cv::Mat rgb_, blob_;                 // reused from frame to frame: no fresh pages per camera
  std::map<uint32_t, Planes> planes_;  // by camera id
};

}  // namespace actformer::vehicle
