// The typed vocabularies' name tables: every value has a name that parses
// back to it, unknown names are refused with the list, and records written
// before the enums existed still read.

#include <gtest/gtest.h>

#include "common/codec/codec_names.h"
#include "common/config/vocabulary.h"

namespace actformer::config {
namespace {

TEST(Vocabulary, EveryNameParsesBackToItsValue) {
  for (RunMode m : {MODE_SINGLE, MODE_ALL_HIT, MODE_ACTIVE, MODE_FEATURE_MAP}) EXPECT_EQ(*parse_run_mode(name_of(m)), m);
  for (SelectorKind s : {SELECTOR_LEARNED, SELECTOR_PRIOR}) EXPECT_EQ(*parse_selector_kind(name_of(s)), s);
  for (int k = OUTCOME_OK; k <= OUTCOME_PARTIAL; ++k) {
    const auto kind = static_cast<OutcomeKind>(k);
    EXPECT_EQ(*parse_outcome_kind(name_of(kind)), kind) << name_of(kind);
  }
  for (msg::FeatureCodec c : {msg::CODEC_FP32, msg::CODEC_FP16, msg::CODEC_INT8, msg::CODEC_PROJECTED}) {
    EXPECT_EQ(*codec::parse_codec(codec::codec_name(c)), c);
  }
  EXPECT_STREQ(name_of(POSE_OUT_OF_WINDOW), "pose_out_of_window");
}

TEST(Vocabulary, UnknownNamesAreRefusedWithTheKnownOnes) {
  auto mode = parse_run_mode("bogus");
  ASSERT_FALSE(mode.is_ok());
  EXPECT_EQ(mode.status().message(), "mode must be single, all_hit, active or feature_map, got 'bogus'");
  EXPECT_FALSE(parse_selector_kind("Learned").is_ok());
  EXPECT_FALSE(codec::parse_codec("").is_ok());
}

TEST(Vocabulary, OutcomesCarryKindDetailAndTheOldLabel) {
  PartnerOutcome p;
  set_outcome(p, OUTCOME_REJECTED, "mask_mismatch");
  EXPECT_EQ(p.kind(), OUTCOME_REJECTED);
  EXPECT_EQ(p.detail(), "mask_mismatch");
  EXPECT_EQ(p.outcome(), "rejected:mask_mismatch");
  EXPECT_EQ(outcome_label(p), "rejected:mask_mismatch");
  set_outcome(p, OUTCOME_OK);
  EXPECT_FALSE(p.has_detail());
  EXPECT_EQ(outcome_label(p), "ok");
}

TEST(Vocabulary, RecordsFromBeforeTheEnumsStillRead) {
  PartnerOutcome old;
  old.set_outcome("error:bad_mask");
  EXPECT_EQ(outcome_kind(old), OUTCOME_ERROR);
  EXPECT_EQ(outcome_label(old), "error:bad_mask");
  old.set_outcome("something_new");
  EXPECT_EQ(outcome_kind(old), OUTCOME_UNSPECIFIED);
  FrameRecord record;
  record.set_mode("feature_map");
  EXPECT_EQ(run_mode_of(record), MODE_FEATURE_MAP);
  record.set_run_mode(MODE_SINGLE);
  EXPECT_EQ(run_mode_of(record), MODE_SINGLE);
}

}  // namespace
}  // namespace actformer::config
