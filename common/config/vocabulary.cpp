#include "common/config/vocabulary.h"

#include "common/core/name_table.h"

namespace actformer::config {
namespace {

constexpr NameTable<RunMode, 4> kModes{
    "mode", {{{MODE_SINGLE, "single"}, {MODE_ALL_HIT, "all_hit"}, {MODE_ACTIVE, "active"}, {MODE_FEATURE_MAP, "feature_map"}}}};
constexpr NameTable<BackboneKind, 3> kBackbones{"backbone", {{{BACKBONE_NET, "net"}, {BACKBONE_SIM, "sim"}, {BACKBONE_ONNX, "onnx"}}}};
constexpr NameTable<SelectorKind, 2> kSelectors{"selector", {{{SELECTOR_LEARNED, "learned"}, {SELECTOR_PRIOR, "prior"}}}};
constexpr NameTable<OutcomeKind, 10> kOutcomes{"outcome",
                                              {{{OUTCOME_OK, "ok"},
                                                {OUTCOME_NO_POSE, "no_pose"},
                                                {OUTCOME_STALE_POSE, "stale_pose"},
                                                {OUTCOME_FUTURE_POSE, "future_pose"},
                                                {OUTCOME_NOT_ASKED, "not_asked"},
                                                {OUTCOME_SEND_FAILED, "send_failed"},
                                                {OUTCOME_TIMEOUT, "timeout"},
                                                {OUTCOME_ERROR, "error"},
                                                {OUTCOME_REJECTED, "rejected"},
                                                {OUTCOME_PARTIAL, "partial"}}}};
constexpr NameTable<PoseRejection, 3> kPoseRejections{"pose rejection",
                                                      {{{POSE_FEATURE_MODEL_MISMATCH, "feature_model_mismatch"},
                                                        {POSE_BAD, "bad_pose"},
                                                        {POSE_OUT_OF_WINDOW, "pose_out_of_window"}}}};

}  // namespace

const char* name_of(RunMode mode) { return kModes.name(mode); }
Result<RunMode> parse_run_mode(std::string_view name) { return kModes.parse(name); }
const char* name_of(BackboneKind backbone) { return kBackbones.name(backbone); }
Result<BackboneKind> parse_backbone_kind(std::string_view name) { return kBackbones.parse(name); }
const char* name_of(SelectorKind selector) { return kSelectors.name(selector); }
Result<SelectorKind> parse_selector_kind(std::string_view name) { return kSelectors.parse(name); }
const char* name_of(OutcomeKind outcome) { return kOutcomes.name(outcome); }
Result<OutcomeKind> parse_outcome_kind(std::string_view name) { return kOutcomes.parse(name); }
const char* name_of(PoseRejection rejection) { return kPoseRejections.name(rejection); }
std::string run_mode_names() { return kModes.known(); }
std::string selector_kind_names() { return kSelectors.known(); }
std::string backbone_kind_names() { return kBackbones.known(); }

std::string outcome_label(OutcomeKind kind, std::string_view detail) {
  std::string label = name_of(kind);
  if (!detail.empty()) label += ":" + std::string(detail);
  return label;
}

void set_outcome(PartnerOutcome& partner, OutcomeKind kind, std::string detail) {
  partner.set_kind(kind);
  partner.set_outcome(outcome_label(kind, detail));
  if (detail.empty()) {
    partner.clear_detail();
  } else {
    partner.set_detail(std::move(detail));
  }
}

OutcomeKind outcome_kind(const PartnerOutcome& partner) {
  if (partner.has_kind()) return partner.kind();
  const std::string& label = partner.outcome();
  auto kind = kOutcomes.parse(std::string_view(label).substr(0, label.find(':')));
  return kind.is_ok() ? *kind : OUTCOME_UNSPECIFIED;
}

std::string outcome_label(const PartnerOutcome& partner) {
  if (!partner.has_kind()) return partner.outcome();
  return outcome_label(partner.kind(), partner.detail());
}

RunMode run_mode_of(const FrameRecord& record) {
  if (record.has_run_mode()) return record.run_mode();
  auto mode = kModes.parse(record.mode());
  return mode.is_ok() ? *mode : MODE_UNSPECIFIED;
}

}  // namespace actformer::config
