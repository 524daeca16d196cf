#include "ego/ego_flags.h"

#include "common/codec/codec_names.h"
#include "common/config/name_check.h"
#include "common/config/vocabulary.h"
#include "common/selection/selector_weights.h"
#include "common/vehicle/backbone_choice.h"

namespace actformer::ego {
namespace {

Result<std::size_t> parse_byte_count(const std::string& text) {
  try {
    std::size_t used = 0;
    const long long n = std::stoll(text, &used);
    if (used == text.size() && n > 0) return static_cast<std::size_t>(n);
  } catch (const std::exception&) {
  }
  return Status::invalid_argument("must be a positive byte count or 'auto', got '" + text + "'");
}

Result<LinkBudgetOptions> resolve_budget(const std::string& text, LinkBudgetOptions budget) {
  if (text.empty()) return budget;
  if (text == "auto") {
    budget.automatic = true;
    return budget;
  }
  auto bytes = parse_byte_count(text);
  if (!bytes.is_ok()) return bytes.status();
  budget.fixed_bytes = *bytes;
  return budget;
}

Result<SelectorOptions> resolve_selector(const EgoFlags& flags) {
  SelectorOptions selector;
  auto kind = config::parse_selector_kind(flags.selector);
  if (!kind.is_ok()) return kind.status();
  selector.kind = *kind;
  if (!flags.weights_path.empty()) {
    auto weights = selection::read_selector_weights(flags.weights_path);
    if (!weights.is_ok()) return Status::invalid_argument("--selector-weights: " + weights.status().message());
    selector.weights = std::move(weights).value();
  }
  selector.eps = flags.eps;
  selector.max_partner_cameras_per_cell = flags.max_cameras_per_cell;
  return selector;
}

Status load_models(const EgoFlags& flags, config::BackboneKind own_backbone, EgoOptions& options) {
  auto model = vehicle::feature_model_for(own_backbone, flags.model_path);
  if (!model.is_ok()) return model.status();
  options.model = std::move(model).value();
  options.partner_models = vehicle::built_in_models();
  for (const std::string& path : flags.partner_model_paths) {
    auto partner = features::load_feature_model(path);
    if (!partner.is_ok()) return Status::invalid_argument("--partner-model: " + partner.status().message());
    options.partner_models.push_back(std::move(partner).value());
  }
  return Status::ok();
}

}  // namespace

void add_ego_flags(CLI::App& app, EgoFlags& flags) {
  EgoOptions& o = flags.options;
  app.add_option("--id", o.ego_id, "connected vehicle index of this ego (default 0); its responses come on FeatureResponse_ego_<id>")
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--model", flags.model_path, "feature model of the ego's own features (default: its backbone's)");
  app.add_option("--partner-model", flags.partner_model_paths, "a further feature model partners may advertise (repeatable; the shipped network's and the simulated one are known)");
  app.add_option("--mode", flags.mode, config::run_mode_names())->check(config::name_check(config::parse_run_mode));
  app.add_option("--eps", flags.eps, "selection threshold on I (default: the selector's own)")->check(CLI::Range(1e-6, 0.999999));
  app.add_option("--codec", flags.codec, codec::codec_names() + " (projected: the feature model's k-channel projection)")
      ->check(config::name_check(codec::parse_codec));
  app.add_option("--reliable-range-m", o.reliable_range_m, "geometric prior: the ego trusts its own view up to this range");
  app.add_option("--max-cameras-per-cell", flags.max_cameras_per_cell,
                 "active: ask at most this many partner cameras per cell (default: 3 learned, 2 prior)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--fusion", flags.fusion, "how cars combine: sum (evidence adds up) or evidence_mean (beliefs weighted by confidence)")
      ->check(CLI::IsMember({"sum", "evidence_mean"}));
  app.add_option("--fusion-prior", o.fusion.prior_weight, "evidence_mean: weight of the 'nothing seen' prior")->check(CLI::Range(0.0, 100.0));
  app.add_option("--fusion-range-m", o.fusion.confident_range_m, "evidence_mean: range at which a sample counts half (<= 0: off)");
  app.add_option("--attention-sigma-m", o.fusion.attention_sigma_m, "how far (m) a sample's decoded object centre may lie from a cell and still count (Gaussian sigma)")->check(CLI::Range(0.1, 50.0));
  app.add_option("--min-score", o.detection.min_score, "the detection head keeps peaks of at least this fused objectness")
      ->check(CLI::Range(0.001, 10.0));
  app.add_option("--same-object-m", o.detection.same_object_m,
                 "a box's centre averages the decoded centres of the peak's neighbouring cells within this many metres of the peak's (0: the peak's alone)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--own-length-m", o.detection.own.length_m,
                 "the ego's footprint: detections centred within it are the ego itself, seen by a partner, and dropped (0: keep them)")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--own-width-m", o.detection.own.width_m, "the ego's footprint's width (see --own-length-m)")->check(CLI::Range(0.0, 20.0));
  app.add_option("--byte-budget", flags.byte_budget,
                 "active: bytes each partner's response may cost per frame, or 'auto' to derive it from the link and the frame deadline")
      ->check(config::name_check([](const std::string& v) { return v == "auto" ? Result<std::size_t>(0) : parse_byte_count(v); }));
  app.add_option("--receive-budget", o.receive_budget_bytes,
                 "active: bytes all partners' responses together may cost per frame (the ego's downlink share); "
                 "the highest-I pairs over every partner are kept (default: unlimited)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40));
  app.add_option("--selector", flags.selector, "active: learned (the selection head) or prior (the geometric prior)")
      ->check(config::name_check(config::parse_selector_kind));
  app.add_option("--selector-weights", flags.weights_path, "learned: SelectorWeights (binary Protobuf) instead of the shipped ones");
  app.add_option("--pose-deadline-ms", o.pose_deadline_ms, "wait this long for partners' poses");
  app.add_option("--max-partner-age-ms", o.max_partner_age_ms,
                 "do not ask a partner whose capture is this much older or newer than the ego's (in ego time, by the partner's clock estimate)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-clock-offset-ms", o.max_clock_offset_ms,
                 "until a partner's clock is estimated, widen its age gate by this much (0: gate the raw stamps)")
      ->check(CLI::Range(0.0, 86'400'000.0));
  app.add_option("--frame-deadline-ms", o.frame_deadline_ms, "wait this long for responses after the requests");
  app.add_option("--max-reasks", o.reask.max_reasks,
                 "ask a partner again, within the frame, for cameras whose parts are missing, at most this often (0: never)")
      ->check(CLI::Range(0, 16));
}

Result<EgoOptions> resolve_ego_options(const EgoFlags& flags, config::BackboneKind own_backbone) {
  EgoOptions options = flags.options;
  auto mode = config::parse_run_mode(flags.mode);
  auto codec = codec::parse_codec(flags.codec);
  auto budget = resolve_budget(flags.byte_budget, options.budget);
  auto selector = resolve_selector(flags);
  for (const Status* s : {&mode.status(), &codec.status(), &budget.status(), &selector.status()}) {
    if (!s->is_ok()) return *s;
  }
  options.mode = *mode;
  options.codec = *codec;
  options.budget = *budget;
  options.selector = std::move(selector).value();
  options.fusion.rule = flags.fusion == "sum" ? FusionRule::kSum : FusionRule::kEvidenceMean;
  if (Status s = load_models(flags, own_backbone, options); !s.is_ok()) return s;
  // The selector's settings follow from the weights and the model: checked
  // here, so a bad combination fails before the process joins the domain.
  auto choice = choose_selector(options.selector, static_cast<int>(query_embedding().rows()));
  if (!choice.is_ok()) return choice.status();
  options.selector.head = choice->head;
  options.selector.eps = choice->eps;
  options.selector.max_partner_cameras_per_cell = choice->max_partner_cameras_per_cell;
  return options;
}

}  // namespace actformer::ego
