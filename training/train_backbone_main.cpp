// actformer_train_backbone: trains the image backbone (backbone_net.h) and
// its learned decoder on simulated camera images with the simulated
// backbone's noise-free output as the target (backbone_samples.h), then
// writes the network as ONNX, its feature model (channels, stride, the
// decoder, the network's input width, and a PCA projection fitted on the
// training images' served features) as Protobuf text, and the loss curve
// (CSV; bench/plot_training.py draws it). The shipped files
// (models/backbone.onnx, models/backbone.pbtxt) are made by
// scripts/train-backbone.

#include <CLI/CLI.hpp>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <map>

#include "common/core/whole_file.h"
#include "common/features/feature_model.h"
#include "common/features/projection_fit.h"
#include "training/backbone_trainer.h"
#include "training/onnx_export.h"

namespace {

using namespace actformer;

Result<std::vector<training::BackboneSample>> samples_of(const std::vector<std::string>& specs, const training::FrameSpec& shape) {
  std::vector<training::BackboneSample> all;
  for (const std::string& text : specs) {
    auto spec = training::parse_frame_spec(text, shape);
    if (!spec.is_ok()) return spec.status();
    auto samples = training::make_backbone_samples(*spec);
    if (!samples.is_ok()) return Status(samples.status().code(), text + ": " + samples.status().message());
    spdlog::info("{}: {} camera images", text, samples->size());
    all.insert(all.end(), std::make_move_iterator(samples->begin()), std::make_move_iterator(samples->end()));
  }
  return all;
}

// The projection fitted to the served features of every 4th training
// image's every 7th pixel, keeping what the model's decoder reads
// (features::ProjectionObjective::kDecoded).
features::ProjectionFit::Fit projection_of(training::BackboneNet& net, const features::FeatureModel& model,
                                           const std::vector<training::BackboneSample>& samples, int rank) {
  torch::NoGradGuard no_grad;
  net->eval();
  features::ProjectionFit fit = features::ProjectionFit::decoded(*model.basis);
  for (std::size_t i = 0; i < samples.size(); i += 4) {
    const torch::Tensor served = net->forward(training::network_input({&samples[i]}, net->options.geometry()))[0];  // C x h x w
    const torch::Tensor vectors = served.reshape({served.size(0), -1}).t().contiguous();  // pixels x C
    for (int64_t p = 0; p < vectors.size(0); p += 7) fit.add(vectors[p].data_ptr<float>(), 1);
  }
  return fit.fit(rank);
}

config::FeatureModel model_of(const training::TrainedBackbone& trained, const std::string& name, int input_width, config::ObjectFrame frame) {
  config::FeatureModel model;
  model.set_name(name);
  model.set_channels(trained.net->options.channels);
  model.set_stride(training::BackboneNetImpl::kStride);
  model.set_network_input_width(input_width);
  model.set_network_input_rays(trained.net->options.rays);
  model.set_network_input_ground_depth(trained.net->options.ground_depth);
  model.set_object_frame(frame);
  for (Eigen::Index r = 0; r < trained.decoder.rows(); ++r) {
    for (Eigen::Index c = 0; c < trained.decoder.cols(); ++c) model.add_decoder(trained.decoder(r, c));
  }
  return model;
}

int fail(const std::string& message) {
  spdlog::error("{}", message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train the image backbone on simulated camera images"};
  std::vector<std::string> train_specs = {"intersection:101,102"}, heldout_specs = {"intersection:1"};
  training::FrameSpec shape;
  shape.frames = 20;
  shape.frame_step = 4;
  shape.egos_per_frame = 0;
  shape.image_width = 400;
  training::BackboneTrainOptions options;
  std::string onnx_out, model_out, curve_path, name = "pixelnet";
  int rank = 8, threads = 1;
  app.add_option("--train", train_specs, "training images, SCENARIO:SEED[,SEED...][:CARS] (repeatable)");
  app.add_option("--heldout", heldout_specs, "held-out images for the curve, same form (repeatable)");
  app.add_option("--frames", shape.frames, "world frames per seed")->check(CLI::Range(1, 100000));
  app.add_option("--frame-step", shape.frame_step, "keep every n-th world frame")->check(CLI::Range(1, 1000));
  app.add_option("--vehicles-per-frame", shape.egos_per_frame, "connected vehicles whose cameras are used (0: all)")->check(CLI::Range(0, 64));
  app.add_option("--image-size", shape.image_width, "camera image width: the network's input width")->check(CLI::Range(16, 8192));
  app.add_option("--channels", options.net.channels, "C, the served channels")->check(CLI::Range(1, 4096));
  app.add_option("--width", options.net.width, "hidden channels at stride 8")->check(CLI::Range(1, 4096));
  app.add_flag("--rays", options.net.rays, "feed the network each pixel's ray (two channels after RGB)");
  app.add_option("--loss", options.loss, "squared (the shipped network's) or fusion_units (the error the fusion reads; training/backbone_loss.h)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, training::BackboneLoss>{
          {"squared", training::BackboneLoss::kSquared}, {"fusion_units", training::BackboneLoss::kFusionUnits}}));
  app.add_option("--object-frame", options.object_frame, "the frame of the learned centre and heading: camera, or ray (common/features/object_frame.h)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, config::ObjectFrame>{{"camera", config::OBJECT_FRAME_CAMERA}, {"ray", config::OBJECT_FRAME_RAY}}));
  app.add_flag("--ground-depth", options.net.ground_depth, "feed the network each pixel's ground-plane depth (one channel after RGB and the rays)");
  app.add_option("--epochs", options.epochs, "passes over the training images")->check(CLI::Range(0, 100000));
  app.add_option("--batch", options.batch, "images per step")->check(CLI::Range(1, 4096));
  app.add_option("--lr", options.learning_rate, "Adam learning rate at the start")->check(CLI::PositiveNumber);
  app.add_option("--final-lr", options.final_learning_rate, "learning rate at the end (cosine decay)")->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "initialisation and image order");
  app.add_option("--threads", threads, "libtorch threads (the weights depend on it)")->check(CLI::Range(1, 256));
  app.add_option("--rank", rank, "k of the projection fitted into the feature model")->check(CLI::Range(1, 4096));
  app.add_option("--name", name, "the feature model's name (agents advertise it)");
  app.add_option("--onnx-out", onnx_out, "the network (ONNX)")->required();
  app.add_option("--model-out", model_out, "its feature model (Protobuf text)")->required();
  app.add_option("--curve", curve_path, "loss curve CSV");
  CLI11_PARSE(app, argc, argv);
  if (rank > options.net.channels) return fail("--rank must be at most --channels");
  torch::set_num_threads(threads);

  const auto t0 = std::chrono::steady_clock::now();
  auto train = samples_of(train_specs, shape);
  if (!train.is_ok()) return fail(train.status().message());
  auto heldout = samples_of(heldout_specs, shape);
  if (!heldout.is_ok()) return fail(heldout.status().message());
  const double data_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("{} training and {} held-out images in {:.1f} s", train->size(), heldout->size(), data_s);
  spdlog::info("the ground plane alone: held-out depth error within 30 m {:.1f}%", 100 * training::ground_prior_depth_error(*heldout));
  training::TrainedBackbone trained = training::train_backbone(*train, *heldout, options, [](const training::BackboneEpoch& e) {
    spdlog::info("epoch {:3d}  train loss {:.5f}  held-out loss {:.5f}  vehicle IoU {:.3f}  depth error within 30 m {:.1f}%  centre error {:.2f} m  ({:.1f} s)", e.epoch,
                 e.train_loss, e.heldout.loss, e.heldout.vehicle_iou, 100 * e.heldout.depth_error_30m, e.heldout.centre_error_m, e.seconds);
  });
  config::FeatureModel model = model_of(trained, name, shape.image_width, options.object_frame);
  auto decoder = features::make_feature_model(model, model_out);
  if (!decoder.is_ok()) return fail(decoder.status().message());
  const features::ProjectionFit::Fit projection = projection_of(trained.net, *decoder, *train, rank);
  features::set_projection(model, projection);
  std::string text;
  google::protobuf::TextFormat::PrintToString(model, &text);
  if (auto check = features::make_feature_model(model, model_out); !check.is_ok()) return fail(check.status().message());
  if (Status s = training::export_onnx(trained.net, onnx_out); !s.is_ok()) return fail(s.message());
  if (Status s = write_whole_file(model_out, text); !s.is_ok()) return fail(s.message());
  if (!curve_path.empty()) {
    std::ofstream csv(curve_path);
    csv << "epoch,train_loss,heldout_loss,heldout_vehicle_iou,heldout_depth_error_30m,heldout_centre_error_m,seconds\n";
    for (const auto& e : trained.curve) {
      csv << e.epoch << ',' << e.train_loss << ',' << e.heldout.loss << ',' << e.heldout.vehicle_iou << ',' << e.heldout.depth_error_30m << ',' << e.heldout.centre_error_m << ','
          << e.seconds << '\n';
    }
  }
  spdlog::info("wrote {} and {} (projection rank {} keeps {:.4f} of the decoded channels); images {:.1f} s, training {:.1f} s", onnx_out, model_out,
               rank, 1 - projection.decoded_error, data_s, trained.curve.empty() ? 0.0 : trained.curve.back().seconds);
  return 0;
}
