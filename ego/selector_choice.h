#pragma once
// Which selector an ego runs in active mode, and its settings, resolved
// from what was asked for. The defaults are the binary's:
//   learned (the default): the selection head with the shipped weights
//     (models/selector.pb) unless weights or a built head are given; eps is
//     the threshold trained with the weights (0.01 if they carry none); at
//     most 3 partner cameras per cell;
//   prior: the geometric prior; eps 0.01; at most 2 partner cameras per cell.
// The 3 and 2 were chosen on validation seeds 7 and 8 of the intersection
// (README, "Learned selection"). Anything given explicitly wins.

#include <optional>

#include "actformer/config/record.pb.h"
#include "actformer/config/selector.pb.h"
#include "common/core/status.h"
#include "common/selection/active_mlp.h"

namespace actformer::ego {

struct SelectorOptions {
  config::SelectorKind kind = config::SELECTOR_LEARNED;
  std::optional<config::SelectorWeights> weights;  // learned: nullopt means the shipped weights
  std::optional<selection::ActiveMlp> head;        // learned: a head built already (tests, the trainer); wins over weights
  std::optional<double> eps;                       // the threshold on I, in (0, 1)
  std::optional<int> max_partner_cameras_per_cell; // >= 1
};

struct SelectorChoice {
  config::SelectorKind kind = config::SELECTOR_LEARNED;
  std::optional<selection::ActiveMlp> head;  // set iff learned
  double eps = 0.01;
  int max_partner_cameras_per_cell = 3;
};

inline constexpr double kDefaultEps = 0.01;
inline constexpr int kLearnedCamerasPerCell = 3;
inline constexpr int kPriorCamerasPerCell = 2;

// The resolved selector for features of `query_dim` channels; an error if
// the weights do not load, take queries of another size, or a setting is
// out of range.
Result<SelectorChoice> choose_selector(const SelectorOptions& options, int query_dim);

}  // namespace actformer::ego
