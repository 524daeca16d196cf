// actformer_train_selector: trains the active-selection head on frames the
// simulator makes (training_frames.h), labelled by the pair oracle
// (pair_oracle.h), and writes the weights the ego loads (SelectorWeights,
// binary Protobuf) and the loss curve (CSV; bench/plot_training.py draws it).
// The shipped weights (models/selector.pb) are made by scripts/train-selector.
//
//   actformer_train_selector --out selector.pb --curve curve.csv

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>

#include "common/config/name_check.h"
#include "common/config/vocabulary.h"
#include "common/features/feature_model.h"
#include "common/vehicle/backbone_choice.h"
#include "training/selector_trainer.h"
#include "training/training_frames.h"

namespace {

using namespace actformer;

Result<std::vector<training::TrainingFrame>> frames_of(const std::vector<std::string>& specs, const training::FrameSpec& shape,
                                                       const features::FeatureModel& model, config::BackboneKind backbone) {
  std::vector<training::TrainingFrame> all;
  for (const std::string& text : specs) {
    auto spec = training::parse_frame_spec(text, shape);
    if (!spec.is_ok()) return spec.status();
    auto frames = training::make_training_frames(*spec, model, backbone, [](const std::string& where) { spdlog::debug("made {}", where); });
    if (!frames.is_ok()) return Status(frames.status().code(), text + ": " + frames.status().message());
    std::size_t pairs = 0, helps = 0, hurts = 0, strong = 0;
    for (const auto& f : *frames) {
      for (const auto& p : f.pairs) {
        helps += p.gain > 0.05f;
        strong += p.gain > 0.5f;
        hurts += p.gain < -0.05f;
      }
      pairs += f.pairs.size();
    }
    spdlog::info("{}: {} frames, {} pairs; gain > 0.05: {}, > 0.5: {}, < -0.05: {}", text, frames->size(), pairs, helps, strong, hurts);
    all.insert(all.end(), std::make_move_iterator(frames->begin()), std::make_move_iterator(frames->end()));
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train ActFormer's active-selection head from simulated frames"};
  std::vector<std::string> train_specs = {"intersection:101,102,103", "scale:201:10"}, heldout_specs = {"intersection:1", "urban_grid:2"};
  training::FrameSpec shape;
  training::TrainOptions options;
  std::string model_path, out, curve_path, backbone_name = config::name_of(config::kDefaultBackbone);
  bool linear = false;
  app.add_option("--train", train_specs, "training frames, SCENARIO:SEED[,SEED...][:CARS] (repeatable)");
  app.add_option("--heldout", heldout_specs, "held-out frames for the curve, same form (repeatable)");
  app.add_option("--frames", shape.frames, "world frames per seed")->check(CLI::Range(1, 100000));
  app.add_option("--frame-step", shape.frame_step, "keep every n-th world frame")->check(CLI::Range(1, 1000));
  app.add_option("--egos-per-frame", shape.egos_per_frame, "connected vehicles that take turns as the ego")->check(CLI::Range(1, 64));
  app.add_option("--image-size", shape.image_width, "camera image width (default: the scenario's)")->check(CLI::Range(16, 8192));
  app.add_option("--backbone", backbone_name, "the vehicles' backbone: " + config::backbone_kind_names())
      ->check(config::name_check(config::parse_backbone_kind));
  app.add_option("--model", model_path, "feature model (default: the backbone's)");
  app.add_option("--epochs", options.epochs, "passes over the training frames (0: write the seeded initial weights)")->check(CLI::Range(0, 100000));
  app.add_option("--lr", options.learning_rate, "Adam learning rate")->check(CLI::PositiveNumber);
  app.add_option("--pair-cost", options.pair_cost, "cost per kept pair (on mean I)")->check(CLI::NonNegativeNumber);
  app.add_option("--gain-margin", options.gain_margin, "a pair is worth asking when its gain exceeds this")->check(CLI::NonNegativeNumber);
  app.add_option("--pos-weight", options.pos_weight, "BCE weight of worth-asking pairs")->check(CLI::PositiveNumber);
  app.add_option("--keep-gain", options.keep_gain, "eps keeps this fraction of the training pairs' gain")->check(CLI::Range(0.01, 1.0));
  app.add_option("--hidden", options.hidden_dim, "hidden width")->check(CLI::Range(1, 4096));
  app.add_flag("--linear", linear, "no ReLU between the layers");
  app.add_option("--seed", options.seed, "initialisation and frame order");
  app.add_option("--out", out, "SelectorWeights, binary Protobuf")->required();
  app.add_option("--curve", curve_path, "loss curve CSV");
  CLI11_PARSE(app, argc, argv);
  options.relu = !linear;

  const config::BackboneKind backbone = *config::parse_backbone_kind(backbone_name);
  auto model = vehicle::feature_model_for(backbone, model_path);
  if (!model.is_ok()) {
    spdlog::error("{}", model.status().message());
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<training::TrainingFrame> train, heldout;
  if (options.epochs > 0) {
    auto t = frames_of(train_specs, shape, *model, backbone);
    auto h = t.is_ok() ? frames_of(heldout_specs, shape, *model, backbone) : t;
    if (!t.is_ok() || !h.is_ok()) {
      spdlog::error("{}", (!t.is_ok() ? t : h).status().message());
      return 2;
    }
    train = std::move(t).value();
    heldout = std::move(h).value();
  }
  const training::KeptShare prior = training::prior_share(heldout, 0.01);
  spdlog::info("the geometric prior (eps 0.01) keeps {:.3f} of the held-out pairs, holding {:.3f} of the gain and {:.3f} of the harm", prior.kept,
               prior.gain_kept, prior.hurt_kept);
  const double data_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const training::TrainResult result = training::train_selector(train, heldout, options, [](const training::EpochStats& s) {
    spdlog::info("epoch {:3d}  train loss {:.5f}  held-out loss {:.5f}  held-out kept {:.3f} holding {:.3f} of the gain, {:.3f} of the harm  ({:.1f} s)",
                 s.epoch, s.train_loss, s.heldout_loss, s.heldout.kept, s.heldout.gain_kept, s.heldout.hurt_kept, s.seconds);
  });
  std::ofstream weights_file(out, std::ios::binary);
  if (!weights_file || !result.weights.SerializeToOstream(&weights_file)) {
    spdlog::error("{}: cannot write", out);
    return 2;
  }
  if (!curve_path.empty()) {
    std::ofstream csv(curve_path);
    csv << "epoch,train_loss,heldout_loss,heldout_kept,heldout_gain_kept,heldout_hurt_kept,seconds\n";
    for (const auto& s : result.curve) {
      csv << s.epoch << ',' << s.train_loss << ',' << s.heldout_loss << ',' << s.heldout.kept << ',' << s.heldout.gain_kept << ','
          << s.heldout.hurt_kept << ',' << s.seconds << '\n';
    }
  }
  spdlog::info("wrote {} (eps {:.4g}); {:.3f} of training pairs worth asking; frames {:.1f} s, training {:.1f} s", out, result.weights.eps(),
               result.positive_fraction, data_s, result.curve.empty() ? 0.0 : result.curve.back().seconds);
  return 0;
}
