#include "ego/selector_choice.h"

#include <string>

#include "common/config/vocabulary.h"
#include "common/selection/selector_weights.h"

namespace actformer::ego {
namespace {

Result<selection::ActiveMlp> learned_head(const SelectorOptions& options, std::optional<double>* trained_eps) {
  if (options.head) return *options.head;
  auto weights = options.weights ? Result<config::SelectorWeights>(*options.weights) : selection::shipped_selector_weights();
  if (!weights.is_ok()) return weights.status();
  if (weights->has_eps()) *trained_eps = weights->eps();
  return selection::ActiveMlp::create(*weights);
}

}  // namespace

Result<SelectorChoice> choose_selector(const SelectorOptions& options, int query_dim) {
  SelectorChoice choice;
  choice.kind = options.kind;
  std::optional<double> trained_eps;
  if (options.kind == config::SELECTOR_LEARNED) {
    auto head = learned_head(options, &trained_eps);
    if (!head.is_ok()) return Status::invalid_argument("selector learned: " + head.status().message());
    if (head->query_dim() != query_dim) {
      return Status::invalid_argument("selector learned: the weights take " + std::to_string(head->query_dim()) +
                                      "-dimensional queries, the feature model makes " + std::to_string(query_dim));
    }
    choice.head.emplace(std::move(head).value());
  } else if (options.kind != config::SELECTOR_PRIOR) {
    return Status::invalid_argument(std::string("unknown selector ") + config::name_of(options.kind));
  }
  choice.eps = options.eps.value_or(trained_eps.value_or(kDefaultEps));
  if (!(choice.eps > 0 && choice.eps < 1)) return Status::invalid_argument("eps must be in (0, 1)");
  const int default_cameras = choice.head ? kLearnedCamerasPerCell : kPriorCamerasPerCell;
  choice.max_partner_cameras_per_cell = options.max_partner_cameras_per_cell.value_or(default_cameras);
  if (choice.max_partner_cameras_per_cell < 1) return Status::invalid_argument("max cameras per cell must be at least 1");
  return choice;
}

}  // namespace actformer::ego
