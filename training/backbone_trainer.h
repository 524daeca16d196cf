#pragma once
// Trains the image backbone (backbone_net.h) and its learned 1 x 1 decoder
// on simulated samples (backbone_samples.h): images in, the teacher's 16
// semantic channels per feature pixel as targets.
//   decoded = D net(image)   (D: 16 x C, no bias: what the feature model carries)
//   loss = backbone_loss(options.loss, decoded, target)   (training/backbone_loss.h).
// Adam, samples in a seeded shuffled order, a fixed thread count: the same samples, options and
// seed give the same weights bit for bit on one machine.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "actformer/config/model.pb.h"
#include "common/features/semantic_layout.h"
#include "training/backbone_loss.h"
#include "training/backbone_net.h"
#include "training/backbone_samples.h"

namespace actformer::training {

struct BackboneTrainOptions {
  BackboneNetOptions net;
  int epochs = 12;
  int batch = 8;
  double learning_rate = 2e-3;
  double final_learning_rate = 2e-4;  // cosine decay to this over the epochs
  uint64_t seed = 1;
  BackboneLoss loss = BackboneLoss::kSquared;
  // The frame the network learns object attributes in: the targets are
  // brought to it (common/features/object_frame.h), and the feature model
  // names it.
  config::ObjectFrame object_frame = config::OBJECT_FRAME_CAMERA;
};

// What the network gets right on some samples.
struct BackboneQuality {
  double loss = 0;
  // IoU of "vehicle" pixels (car + truck share >= 0.5), predicted against target.
  double vehicle_iou = 0;
  // Mean |depth error| / depth over pixels whose target surface is within 30 m.
  double depth_error_30m = 0;
  // Mean ground-plane distance (m) of the decoded object centre from the
  // target's, over pixels whose target objectness is >= 0.5.
  double centre_error_m = 0;
};

struct BackboneEpoch {
  int epoch = 0;  // 0: before training
  double train_loss = 0;
  BackboneQuality heldout;
  double seconds = 0;  // since training started
};

struct TrainedBackbone {
  BackboneNet net{nullptr};
  Eigen::MatrixXf decoder;  // 16 x C
  std::vector<BackboneEpoch> curve;
};

// The network's input for `samples` (all of one image size): [n, 3 + planes, H, W],
// RGB in [0, 1], then the `geometry` planes of vehicle::network_geometry:
// exactly what OnnxBackbone feeds the exported network.
torch::Tensor network_input(const std::vector<const BackboneSample*>& samples, vehicle::NetworkGeometry geometry);

TrainedBackbone train_backbone(const std::vector<BackboneSample>& train, const std::vector<BackboneSample>& heldout,
                               const BackboneTrainOptions& options, const std::function<void(const BackboneEpoch&)>& progress = {});

// The depth error within 30 m (as BackboneQuality's) of the ground plane
// alone (network_geometry.h's ground depth, averaged over each feature
// pixel's block): what a network that only copied that input would reach.
double ground_prior_depth_error(const std::vector<BackboneSample>& samples);

// The quality of `net` and `decoder` (16 x C) on `samples`, its attributes in `frame`.
BackboneQuality evaluate_backbone(BackboneNet& net, const Eigen::MatrixXf& decoder, const std::vector<BackboneSample>& samples,
                                  BackboneLoss loss = BackboneLoss::kSquared, config::ObjectFrame frame = config::OBJECT_FRAME_CAMERA);

}  // namespace actformer::training
