#pragma once
// The ego's command line: the flags actformer_ego takes, and how they
// resolve into EgoOptions. Every name (mode, selector, codec, fusion rule)
// is checked when the command line is parsed; loading the feature models
// and the selector weights, and the settings that follow from them, happen
// in resolve_ego_options (selector_choice.h has the selector's defaults).

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/core/status.h"
#include "common/config/vocabulary.h"
#include "ego/ego_node.h"

namespace actformer::ego {

struct EgoFlags {
  std::string model_path;                       // the ego's own feature model (default: its backbone's)
  std::vector<std::string> partner_model_paths; // further models partners may advertise
  std::string mode = "active";
  std::string codec = "fp16";
  std::string selector = "learned";
  std::string weights_path;                     // learned: instead of the shipped weights
  std::string fusion = "evidence_mean";
  std::string byte_budget;                      // "", "auto" or a positive byte count
  std::optional<double> eps;
  std::optional<int> max_cameras_per_cell;
  EgoOptions options;                           // what the flags write straight into (deadlines, fusion numbers)
};

// Adds the ego's flags to `app`; they write into `flags`.
void add_ego_flags(CLI::App& app, EgoFlags& flags);

// The node's options: names to values, models and weights loaded, the
// selector resolved (its eps and cameras per cell, checked against the
// model). Errors name the flag.
// `own_backbone` chooses the default of --model (vehicle::feature_model_for).
Result<EgoOptions> resolve_ego_options(const EgoFlags& flags, config::BackboneKind own_backbone = config::kDefaultBackbone);

}  // namespace actformer::ego
