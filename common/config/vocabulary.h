#pragma once
// The names of record.proto's vocabularies (modes, selectors, partner
// outcomes, pose rejections): one table each, used by command lines, logs,
// records and JSON alike. Parsing refuses an unknown name with the list of
// known ones.

#include <string>
#include <string_view>

#include "actformer/config/record.pb.h"
#include "common/core/status.h"

namespace actformer::config {

const char* name_of(RunMode mode);                // "single", "all_hit", "active", "feature_map"
Result<RunMode> parse_run_mode(std::string_view name);
const char* name_of(SelectorKind selector);       // "learned", "prior"
Result<SelectorKind> parse_selector_kind(std::string_view name);
// The backbone every vehicle (and tool) runs unless told otherwise.
inline constexpr BackboneKind kDefaultBackbone = BACKBONE_SIM;
const char* name_of(BackboneKind backbone);       // "net", "sim", "onnx"
Result<BackboneKind> parse_backbone_kind(std::string_view name);
const char* name_of(OutcomeKind outcome);         // "ok", "no_pose", ..., "rejected"
Result<OutcomeKind> parse_outcome_kind(std::string_view name);
const char* name_of(PoseRejection rejection);     // "feature_model_mismatch", "bad_pose", "pose_out_of_window"

// Every mode and selector name, in order ("single, all_hit, active or feature_map").
std::string run_mode_names();
std::string selector_kind_names();
std::string backbone_kind_names();

// Fills a record's outcome: kind, detail, and the label older readers read.
void set_outcome(PartnerOutcome& partner, OutcomeKind kind, std::string detail = "");
// The outcome's kind; for records written before `kind` existed, parsed
// from the label (an unknown label: OUTCOME_UNSPECIFIED).
OutcomeKind outcome_kind(const PartnerOutcome& partner);
// "ok", "timeout", "error:bad_mask", "rejected:mask_mismatch", ...
std::string outcome_label(OutcomeKind kind, std::string_view detail);
std::string outcome_label(const PartnerOutcome& partner);

// Modes and their records: a record's mode, from run_mode or (older
// records) the name.
RunMode run_mode_of(const FrameRecord& record);

}  // namespace actformer::config
