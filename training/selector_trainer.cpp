#include "training/selector_trainer.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>

#include "training/selector_net.h"

namespace actformer::training {
namespace {

struct FrameTensors {
  torch::Tensor queries, cameras, cell, camera, label, gain;
};

FrameTensors to_tensors(const TrainingFrame& f, double gain_margin) {
  FrameTensors t;
  // Eigen is column-major: query_dim x cells is cells x query_dim row-major.
  t.queries = torch::from_blob(const_cast<float*>(f.queries.data()), {f.queries.cols(), f.queries.rows()}, torch::kFloat32).clone();
  t.cameras = torch::empty({static_cast<int64_t>(f.ego_to_image.size()), 16}, torch::kFloat32);
  for (std::size_t c = 0; c < f.ego_to_image.size(); ++c) {
    for (int i = 0; i < 16; ++i) t.cameras[static_cast<int64_t>(c)][i] = static_cast<float>(f.ego_to_image[c](i / 4, i % 4));
  }
  const auto n = static_cast<int64_t>(f.pairs.size());
  t.cell = torch::empty({n}, torch::kInt64);
  t.camera = torch::empty({n}, torch::kInt64);
  t.gain = torch::empty({n}, torch::kFloat32);
  auto cell = t.cell.accessor<int64_t, 1>();
  auto camera = t.camera.accessor<int64_t, 1>();
  auto gain = t.gain.accessor<float, 1>();
  for (int64_t i = 0; i < n; ++i) {
    cell[i] = f.pairs[i].cell;
    camera[i] = f.pairs[i].camera;
    gain[i] = f.pairs[i].gain;
  }
  t.label = (t.gain > gain_margin).to(torch::kFloat32);
  return t;
}

torch::Tensor frame_loss(SelectorNet& net, const FrameTensors& t, const TrainOptions& o) {
  const torch::Tensor logits = net->forward(t.queries, t.cameras, t.cell, t.camera);
  const torch::Tensor bce = torch::nn::functional::binary_cross_entropy_with_logits(
      logits, t.label, torch::nn::functional::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(torch::full({1}, o.pos_weight)));
  return bce + o.pair_cost * torch::sigmoid(logits).mean();
}

double mean_loss(SelectorNet& net, const std::vector<FrameTensors>& frames, const TrainOptions& o) {
  torch::NoGradGuard no_grad;
  double sum = 0;
  for (const FrameTensors& t : frames) sum += frame_loss(net, t, o).item<double>();
  return frames.empty() ? 0 : sum / static_cast<double>(frames.size());
}

struct ScoredPair {
  float p, gain;  // probability of being worth asking (or I), oracle gain
};

std::vector<ScoredPair> scored_pairs(SelectorNet& net, const std::vector<FrameTensors>& frames) {
  torch::NoGradGuard no_grad;
  std::vector<ScoredPair> out;
  for (const FrameTensors& t : frames) {
    const torch::Tensor p = torch::sigmoid(net->forward(t.queries, t.cameras, t.cell, t.camera)).contiguous();
    for (int64_t i = 0; i < p.numel(); ++i) out.push_back({p.data_ptr<float>()[i], t.gain.data_ptr<float>()[i]});
  }
  return out;
}

// The largest eps whose kept pairs (p > eps) hold keep_gain of the positive gain.
double choose_eps(std::vector<ScoredPair> scored, double keep_gain) {
  std::sort(scored.begin(), scored.end(), [](const ScoredPair& a, const ScoredPair& b) { return a.p > b.p; });
  double total = 0;
  for (const ScoredPair& s : scored) total += std::max(s.gain, 0.f);
  double held = 0;
  for (std::size_t i = 0; i < scored.size(); ++i) {
    held += std::max(scored[i].gain, 0.f);
    if (held >= keep_gain * total) {
      const float below = i + 1 < scored.size() ? scored[i + 1].p : 0.f;
      return std::clamp(0.5 * (static_cast<double>(scored[i].p) + below), 1e-6, 0.999999);
    }
  }
  return 1e-6;
}

// Fractions of the pairs, of their positive gain and of their negative gain that p > eps keeps.
KeptShare kept_share(const std::vector<ScoredPair>& scored, double eps) {
  double kept = 0, gain = 0, gain_kept = 0, hurt = 0, hurt_kept = 0;
  for (const ScoredPair& s : scored) {
    const bool keep = s.p > eps;
    kept += keep;
    gain += std::max(s.gain, 0.f);
    hurt += std::max(-s.gain, 0.f);
    gain_kept += keep ? std::max(s.gain, 0.f) : 0;
    hurt_kept += keep ? std::max(-s.gain, 0.f) : 0;
  }
  return {scored.empty() ? 0 : kept / static_cast<double>(scored.size()), gain > 0 ? gain_kept / gain : 0, hurt > 0 ? hurt_kept / hurt : 0};
}

}  // namespace

KeptShare prior_share(const std::vector<TrainingFrame>& frames, double eps) {
  std::vector<ScoredPair> scored;
  for (const TrainingFrame& f : frames) {
    for (const PairExample& p : f.pairs) scored.push_back({p.prior, p.gain});
  }
  return kept_share(scored, eps);
}

TrainResult train_selector(const std::vector<TrainingFrame>& train, const std::vector<TrainingFrame>& heldout, const TrainOptions& o,
                           const std::function<void(const EpochStats&)>& progress) {
  torch::set_num_threads(1);
  torch::manual_seed(o.seed);
  const int query_dim = train.empty() ? 256 : static_cast<int>(train.front().queries.rows());
  SelectorNet net(query_dim, o.pose_dim, o.hidden_dim, o.relu);
  std::vector<FrameTensors> train_t, heldout_t;
  for (const TrainingFrame& f : train) train_t.push_back(to_tensors(f, o.gain_margin));
  for (const TrainingFrame& f : heldout) heldout_t.push_back(to_tensors(f, o.gain_margin));
  TrainResult result;
  double positives = 0, pairs = 0;
  for (const FrameTensors& t : train_t) {
    positives += t.label.sum().item<double>();
    pairs += static_cast<double>(t.label.numel());
  }
  result.positive_fraction = pairs > 0 ? positives / pairs : 0;

  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  std::mt19937_64 rng(o.seed);
  std::vector<std::size_t> order(train_t.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto start = std::chrono::steady_clock::now();
  // The curve's eps comes from a sample of the training frames (every
  // frame costs a forward pass per epoch); the shipped eps from all of them.
  std::vector<FrameTensors> eps_sample;
  for (std::size_t i = 0; i < train_t.size(); i += std::max<std::size_t>(1, train_t.size() / 40)) eps_sample.push_back(train_t[i]);
  auto record = [&](int epoch, double train_loss) {
    EpochStats s;
    s.epoch = epoch;
    s.train_loss = train_loss;
    s.heldout_loss = mean_loss(net, heldout_t, o);
    s.heldout = kept_share(scored_pairs(net, heldout_t), choose_eps(scored_pairs(net, eps_sample), o.keep_gain));
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.curve.push_back(s);
    if (progress) progress(s);
  };
  record(0, mean_loss(net, train_t, o));
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    double sum = 0;
    for (std::size_t i : order) {
      adam.zero_grad();
      const torch::Tensor loss = frame_loss(net, train_t[i], o);
      loss.backward();
      adam.step();
      sum += loss.item<double>();
    }
    record(epoch, train_t.empty() ? 0 : sum / static_cast<double>(train_t.size()));
  }
  result.weights = net->to_weights();
  result.weights.set_eps(choose_eps(scored_pairs(net, train_t), o.keep_gain));
  return result;
}

}  // namespace actformer::training
