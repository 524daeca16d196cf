// actformer_fit_projection: the channel-reducing codec's projection by PCA.
// Runs the scenario's world, captures every connected vehicle's features
// through the simulated backbone on `--frames` frames, takes the served
// vectors of every `--pixel-step`-th feature pixel, and writes the feature
// model with the top `--rank` principal directions (uncentred, so P^T P f
// reconstructs f itself) as its projection. Deterministic for a scenario,
// model and flags.
//
//   actformer_fit_projection --rank 8 --out models/simulated_k8.pbtxt

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <fstream>

#include "common/config/scenario_loader.h"
#include "common/features/feature_model.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/simulated_sensors.h"

namespace {

using namespace actformer;

// Adds the served vectors of every step-th pixel of each camera to the second-moment matrix.
void accumulate(const vehicle::FrameFeatures& frame, int step, Eigen::MatrixXd& moment, std::size_t& count) {
  for (const vehicle::CameraFeatures& cam : frame.cameras) {
    const std::size_t pixels = static_cast<std::size_t>(cam.map.width) * cam.map.height;
    std::vector<float> picked;
    for (std::size_t p = 0; p < pixels; p += static_cast<std::size_t>(step)) {
      const float* v = cam.map.data.data() + p * cam.map.channels;
      picked.insert(picked.end(), v, v + cam.map.channels);
    }
    const std::size_t n = picked.size() / cam.map.channels;
    const std::vector<float> served = cam.serve(picked, n);
    const Eigen::Map<const Eigen::MatrixXf> x(served.data(), cam.served_channels(), static_cast<Eigen::Index>(n));
    moment += (x * x.transpose()).cast<double>();
    count += n;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fit the projected codec's k x C projection by PCA of simulated features"};
  std::string scenario_name = sim::kDefaultScenario, model_path, out;
  int rank = 8, frames = 10, step = 7;
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--model", model_path, "feature model to add the projection to (default: built-in)");
  app.add_option("--rank", rank, "k, channels kept")->check(CLI::Range(1, 4096));
  app.add_option("--frames", frames, "frames to fit on")->check(CLI::Range(1, 10000));
  app.add_option("--pixel-step", step, "use every n-th feature pixel")->check(CLI::Range(1, 1000));
  app.add_option("--out", out, "the feature model with the projection (Protobuf text)")->required();
  CLI11_PARSE(app, argc, argv);

  auto scenario = sim::load_scenario(scenario_name);
  auto model = features::load_feature_model(model_path);
  if (!scenario.is_ok() || !model.is_ok()) {
    spdlog::error("{}", !scenario.is_ok() ? scenario.status().message() : model.status().message());
    return 2;
  }
  if (rank > model->channels()) {
    spdlog::error("--rank {}: the model serves {} channels", rank, model->channels());
    return 2;
  }
  auto world = sim::World::create(*scenario);
  if (!world.is_ok()) {
    spdlog::error("{}", world.status().message());
    return 2;
  }
  auto history = std::make_shared<sim::WorldHistory>(4);
  std::vector<std::unique_ptr<sim::SimulatedSensors>> vehicles;
  for (int v = 0; v < scenario->connected().count(); ++v) {
    vehicles.push_back(std::make_unique<sim::SimulatedSensors>(*scenario, static_cast<uint32_t>(v), history, *model));
  }
  Eigen::MatrixXd moment = Eigen::MatrixXd::Zero(model->channels(), model->channels());
  std::size_t count = 0;
  for (int f = 0; f < frames; ++f) {
    auto frame = std::make_shared<sim::WorldFrame>();
    frame->frame_id = static_cast<uint64_t>(f);
    frame->actors = world->actors();
    history->push(frame);
    for (auto& sensors : vehicles) {
      auto features = sensors->capture({static_cast<uint64_t>(f), 0, false, 0});
      if (!features.is_ok()) {
        spdlog::error("frame {}: {}", f, features.status().message());
        return 2;
      }
      accumulate(*features, step, moment, count);
    }
    world->step();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pca(moment / static_cast<double>(std::max<std::size_t>(count, 1)));
  const Eigen::VectorXd energy = pca.eigenvalues().reverse();  // descending
  const Eigen::MatrixXd top = pca.eigenvectors().rowwise().reverse().leftCols(rank);  // C x k, orthonormal columns
  config::FeatureModel out_model = model->config;
  out_model.clear_projection();
  out_model.set_projection_rank(rank);
  for (Eigen::Index r = 0; r < rank; ++r) {
    for (Eigen::Index c = 0; c < top.rows(); ++c) out_model.add_projection(static_cast<float>(top(c, r)));
  }
  out_model.set_name(model->name() + "+pca" + std::to_string(rank));
  std::string text;
  google::protobuf::TextFormat::PrintToString(out_model, &text);
  std::ofstream(out) << text;
  if (auto check = features::load_feature_model(out); !check.is_ok()) {
    spdlog::error("{}", check.status().message());
    return 2;
  }
  spdlog::info("wrote {}: rank {} of {} channels keeps {:.6f} of the energy ({} vectors, {} frames)", out, rank, model->channels(),
               energy.head(rank).sum() / std::max(energy.sum(), 1e-30), count, frames);
  return 0;
}
