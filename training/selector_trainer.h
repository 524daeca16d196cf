#pragma once
// Trains the selection head (selector_net.h) on oracle-labelled pairs
// (pair_oracle.h, training_frames.h). Per frame (one ego, one world frame):
//   loss = BCE(logit, gain > gain_margin; pos_weight) + pair_cost * mean sigmoid(logit)
// The second term is the cost on kept pairs: it pulls I down wherever a pair
// adds nothing, so fewer pairs pass eps. Adam, frames in a seeded shuffled
// order, one thread: the same frames, options and seed give the same
// weights bit for bit on one machine.
//
// The eps shipped with the weights is the largest threshold at which the
// kept training pairs still hold keep_gain of the training pairs' total
// positive gain (an ego given no --eps uses it).

#include <cstdint>
#include <functional>
#include <vector>

#include "actformer/config/selector.pb.h"
#include "training/training_frames.h"

namespace actformer::training {

struct TrainOptions {
  int epochs = 12;
  double learning_rate = 1e-3;
  double pair_cost = 0.05;
  double gain_margin = 0.05;
  double pos_weight = 1.0;
  double keep_gain = 0.9;
  int hidden_dim = 128;
  int pose_dim = 256;
  bool relu = true;
  uint64_t seed = 1;
};

// Of some pairs, the shares that I > eps keeps: of the pairs, of their
// positive gain, and of their negative gain (pairs that mislead).
struct KeptShare {
  double kept = 0, gain_kept = 0, hurt_kept = 0;
};
// What the geometric prior keeps of the frames' pairs (its I > eps), for comparison.
KeptShare prior_share(const std::vector<TrainingFrame>& frames, double eps);

struct EpochStats {
  int epoch = 0;  // 0: before training
  double train_loss = 0, heldout_loss = 0;
  KeptShare heldout;   // of the held-out pairs, at the eps chosen on the training pairs
  double seconds = 0;  // since training started
};

struct TrainResult {
  config::SelectorWeights weights;  // with eps set
  std::vector<EpochStats> curve;
  double positive_fraction = 0;     // of training pairs
};

// epochs 0: the initial (random, seeded) weights, eps from them.
TrainResult train_selector(const std::vector<TrainingFrame>& train, const std::vector<TrainingFrame>& heldout, const TrainOptions& options,
                           const std::function<void(const EpochStats&)>& progress = {});

}  // namespace actformer::training
