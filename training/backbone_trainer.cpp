#include "training/backbone_trainer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "common/features/object_frame.h"
#include "common/vehicle/onnx_backbone.h"
#include "training/backbone_loss.h"

namespace actformer::training {
namespace {

namespace F = features;

struct Tensors {
  torch::Tensor images;   // uint8 [N, 3, H, W], RGB
  torch::Tensor targets;  // float [N, 16, h, w]
  std::vector<const BackboneSample*> samples;
  vehicle::NetworkGeometry geometry;
  torch::Tensor rays;  // float [N, 2, h, w], each target pixel's ray; OBJECT_FRAME_RAY only
};

torch::Tensor rgb_of(const cv::Mat& bgr) {
  const torch::Tensor hwc = torch::from_blob(const_cast<uint8_t*>(bgr.ptr<uint8_t>()), {bgr.rows, bgr.cols, 3}, torch::kUInt8);
  return hwc.flip({2}).permute({2, 0, 1});  // BGR -> RGB, HWC -> CHW
}

torch::Tensor geometry_of(const BackboneSample& s, vehicle::NetworkGeometry geometry) {
  std::vector<float> planes = vehicle::network_geometry(s.camera, s.bgr.cols, s.bgr.rows, geometry);
  return torch::from_blob(planes.data(), {geometry.planes(), s.bgr.rows, s.bgr.cols}, torch::kFloat32).clone();
}

// Each target pixel's ray (x / z, y / z): [2, h, w]. Target pixel (i, j) is image point ((j + 0.5) s, (i + 0.5) s), s the stride.
torch::Tensor target_rays(const BackboneSample& s) {
  torch::Tensor rays = torch::empty({2, s.height, s.width});
  auto r = rays.accessor<float, 3>();
  const double stride = BackboneNetImpl::kStride;
  for (int i = 0; i < s.height; ++i) {
    for (int j = 0; j < s.width; ++j) {
      const Eigen::Vector2d ray = features::ray_of(s.camera, {(j + 0.5) * stride, (i + 0.5) * stride});
      r[0][i][j] = static_cast<float>(ray.x());
      r[1][i][j] = static_cast<float>(ray.y());
    }
  }
  return rays;
}

// The target of `s` ([16, h, w]) with its attributes in `frame`.
torch::Tensor target_in(const BackboneSample& s, config::ObjectFrame frame, const torch::Tensor& rays) {
  const torch::Tensor camera = torch::from_blob(const_cast<float*>(s.target.data()), {F::kSemanticChannels, s.height, s.width}, torch::kFloat32);
  if (frame == config::OBJECT_FRAME_CAMERA) return camera;
  torch::Tensor out = camera.clone();
  float* channels = out.data_ptr<float>();
  const float* ray = rays.data_ptr<float>();
  const std::size_t plane = static_cast<std::size_t>(s.height) * s.width;
  std::array<float, F::kSemanticChannels> pixel;
  for (std::size_t p = 0; p < plane; ++p) {
    for (int c = 0; c < F::kSemanticChannels; ++c) pixel[c] = channels[c * plane + p];
    features::camera_to_ray_frame(pixel.data(), ray[p], ray[plane + p]);
    for (int c = 0; c < F::kSemanticChannels; ++c) channels[c * plane + p] = pixel[c];
  }
  return out;
}

Tensors tensors_of(const std::vector<BackboneSample>& samples, vehicle::NetworkGeometry geometry, config::ObjectFrame frame) {
  const int64_t n = static_cast<int64_t>(samples.size());
  if (n == 0) return {torch::empty({0, 3, 1, 1}, torch::kUInt8), torch::empty({0, F::kSemanticChannels, 1, 1}), {}, geometry, {}};
  const int64_t h = samples[0].bgr.rows, w = samples[0].bgr.cols, th = samples[0].height, tw = samples[0].width;
  Tensors t{torch::empty({n, 3, h, w}, torch::kUInt8), torch::empty({n, F::kSemanticChannels, th, tw}), {}, geometry, {}};
  if (frame != config::OBJECT_FRAME_CAMERA) t.rays = torch::empty({n, 2, th, tw});
  for (int64_t i = 0; i < n; ++i) {
    const BackboneSample& s = samples[static_cast<std::size_t>(i)];
    if (s.bgr.rows != h || s.bgr.cols != w || s.height != th || s.width != tw || !s.bgr.isContinuous()) {
      throw std::invalid_argument("backbone samples must share one image size: " + s.source);
    }
    t.images[i] = rgb_of(s.bgr);
    t.samples.push_back(&s);
    const torch::Tensor rays = t.rays.defined() ? target_rays(s) : torch::Tensor();
    if (rays.defined()) t.rays[i] = rays;
    t.targets[i] = target_in(s, frame, rays);
  }
  return t;
}

torch::Tensor batch_images(const Tensors& t, const torch::Tensor& index) {
  const torch::Tensor rgb = t.images.index_select(0, index).to(torch::kFloat32).div_(255.0);
  if (t.geometry.planes() == 0) return rgb;
  std::vector<torch::Tensor> planes;
  for (int64_t i = 0; i < index.size(0); ++i) {
    planes.push_back(geometry_of(*t.samples[static_cast<std::size_t>(index[i].item<int64_t>())], t.geometry));
  }
  return torch::cat({rgb, torch::stack(planes)}, 1);
}

double cosine_rate(const BackboneTrainOptions& o, int epoch) {
  if (o.epochs <= 1) return o.learning_rate;
  const double progress = static_cast<double>(epoch) / (o.epochs - 1);
  return o.final_learning_rate + 0.5 * (o.learning_rate - o.final_learning_rate) * (1 + std::cos(3.14159265358979323846 * progress));
}

torch::Tensor decoder_weight(const Eigen::MatrixXf& decoder) {
  torch::Tensor w = torch::empty({decoder.rows(), decoder.cols(), 1, 1});
  for (Eigen::Index r = 0; r < decoder.rows(); ++r) {
    for (Eigen::Index c = 0; c < decoder.cols(); ++c) w[r][c][0][0] = decoder(r, c);
  }
  return w;
}

BackboneQuality quality_of(BackboneNet& net, const torch::Tensor& decoder, const Tensors& t, BackboneLoss kind) {
  BackboneQuality q;
  const int64_t n = t.images.size(0);
  if (n == 0) return q;
  torch::NoGradGuard no_grad;
  net->eval();
  double loss = 0, inter = 0, uni = 0, depth_error = 0, depth_pixels = 0;
  CentreError centre;
  for (int64_t start = 0; start < n; start += 8) {
    const torch::Tensor index = torch::arange(start, std::min(n, start + 8), torch::kLong);
    const torch::Tensor decoded = torch::conv2d(net->forward(batch_images(t, index)), decoder);
    const torch::Tensor target = t.targets.index_select(0, index);
    loss += backbone_loss(kind, decoded, target).item<double>() * index.size(0);
    const CentreError c = centre_error(decoded, target, t.rays.defined() ? t.rays.index_select(0, index) : torch::Tensor());
    centre.metres_sum += c.metres_sum;
    centre.pixels += c.pixels;
    const torch::Tensor pv = (decoded.select(1, F::kObjCar) + decoded.select(1, F::kObjTruck)) >= 0.5;
    const torch::Tensor tv = (target.select(1, F::kObjCar) + target.select(1, F::kObjTruck)) >= 0.5;
    inter += (pv & tv).sum().item<double>();
    uni += (pv | tv).sum().item<double>();
    const torch::Tensor depth = target.select(1, F::kSurfaceDepth) * F::kDepthScale;
    const torch::Tensor near = depth <= 30.0;
    const torch::Tensor error = ((decoded.select(1, F::kSurfaceDepth) * F::kDepthScale - depth).abs() / depth.clamp_min(0.5));
    depth_error += error.masked_select(near).sum().item<double>();
    depth_pixels += near.sum().item<double>();
  }
  net->train();
  q.loss = loss / n;
  q.vehicle_iou = uni > 0 ? inter / uni : 0;
  q.depth_error_30m = depth_pixels > 0 ? depth_error / depth_pixels : 0;
  q.centre_error_m = centre.pixels > 0 ? centre.metres_sum / centre.pixels : 0;
  return q;
}

Eigen::MatrixXf to_matrix(const torch::Tensor& weight) {  // [16, C, 1, 1]
  const torch::Tensor w = weight.detach().reshape({weight.size(0), weight.size(1)}).contiguous();
  Eigen::MatrixXf m(w.size(0), w.size(1));
  for (int64_t r = 0; r < w.size(0); ++r) {
    for (int64_t c = 0; c < w.size(1); ++c) m(r, c) = w[r][c].item<float>();
  }
  return m;
}

}  // namespace

torch::Tensor network_input(const std::vector<const BackboneSample*>& samples, vehicle::NetworkGeometry geometry) {
  std::vector<torch::Tensor> images;
  for (const BackboneSample* s : samples) {
    torch::Tensor rgb = rgb_of(s->bgr).to(torch::kFloat32).div(255.0);
    images.push_back(geometry.planes() > 0 ? torch::cat({rgb, geometry_of(*s, geometry)}, 0) : rgb);
  }
  return torch::stack(images);
}

double ground_prior_depth_error(const std::vector<BackboneSample>& samples) {
  double error = 0, pixels = 0;
  for (const BackboneSample& s : samples) {
    const std::vector<float> ground = vehicle::network_geometry(s.camera, s.bgr.cols, s.bgr.rows, {.ground_depth = true});
    const std::size_t plane = static_cast<std::size_t>(s.width) * s.height;
    for (int fy = 0; fy < s.height; ++fy) {
      for (int fx = 0; fx < s.width; ++fx) {
        const float target = s.target[F::kSurfaceDepth * plane + static_cast<std::size_t>(fy) * s.width + fx] * F::kDepthScale;
        if (target > 30) continue;
        double sum = 0;
        int n = 0;
        for (int y = fy * BackboneNetImpl::kStride; y < std::min((fy + 1) * BackboneNetImpl::kStride, s.bgr.rows); ++y) {
          for (int x = fx * BackboneNetImpl::kStride; x < std::min((fx + 1) * BackboneNetImpl::kStride, s.bgr.cols); ++x, ++n) {
            sum += ground[static_cast<std::size_t>(y) * s.bgr.cols + x] * F::kDepthScale;
          }
        }
        const double prior = sum / std::max(n, 1);
        if (prior > 30) continue;  // at or above the horizon: the plane says nothing
        error += std::abs(prior - target) / std::max(target, 0.5f);
        pixels += 1;
      }
    }
  }
  return pixels > 0 ? error / pixels : 0;
}

BackboneQuality evaluate_backbone(BackboneNet& net, const Eigen::MatrixXf& decoder, const std::vector<BackboneSample>& samples, BackboneLoss loss,
                                  config::ObjectFrame frame) {
  return quality_of(net, decoder_weight(decoder), tensors_of(samples, net->options.geometry(), frame), loss);
}

TrainedBackbone train_backbone(const std::vector<BackboneSample>& train, const std::vector<BackboneSample>& heldout,
                               const BackboneTrainOptions& options, const std::function<void(const BackboneEpoch&)>& progress) {
  torch::manual_seed(options.seed);
  TrainedBackbone result;
  result.net = BackboneNet(options.net);
  torch::nn::Conv2d decoder(torch::nn::Conv2dOptions(options.net.channels, F::kSemanticChannels, 1).bias(false));
  const Tensors train_set = tensors_of(train, options.net.geometry(), options.object_frame),
                heldout_set = tensors_of(heldout, options.net.geometry(), options.object_frame);
  std::vector<torch::Tensor> parameters = result.net->parameters();
  for (const torch::Tensor& p : decoder->parameters()) parameters.push_back(p);
  torch::optim::Adam adam(parameters, torch::optim::AdamOptions(options.learning_rate));
  std::mt19937_64 order_rng(options.seed);
  std::vector<int64_t> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto record = [&](int epoch, double train_loss) {
    BackboneEpoch e{epoch, train_loss, quality_of(result.net, decoder->weight, heldout_set, options.loss), seconds()};
    result.curve.push_back(e);
    if (progress) progress(e);
  };
  record(0, quality_of(result.net, decoder->weight, train_set, options.loss).loss);
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(cosine_rate(options, epoch - 1));
    std::shuffle(order.begin(), order.end(), order_rng);
    double loss_sum = 0;
    for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(options.batch)) {
      const std::size_t end = std::min(order.size(), start + static_cast<std::size_t>(options.batch));
      const torch::Tensor index = torch::from_blob(order.data() + start, {static_cast<int64_t>(end - start)}, torch::kLong).clone();
      const torch::Tensor loss =
          backbone_loss(options.loss, decoder->forward(result.net->forward(batch_images(train_set, index))), train_set.targets.index_select(0, index));
      adam.zero_grad();
      loss.backward();
      adam.step();
      loss_sum += loss.item<double>() * static_cast<double>(end - start);
    }
    record(epoch, loss_sum / std::max<std::size_t>(order.size(), 1));
  }
  result.decoder = to_matrix(decoder->weight);
  return result;
}

}  // namespace actformer::training
