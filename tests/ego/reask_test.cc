// Recovery within the frame (docs/WIRE.md): a partner's answer arrives in
// parts, one per camera; a part that is dropped, corrupt (its checksum
// fails at the reader) or late is asked for again, within the frame's
// deadline; a duplicate is ignored and counted; a partner still missing
// cameras at the deadline is partial and the cameras that arrived are fused.
// Agent 1 is a plain real agent; agent 2's parts pass a tap that loses them.

#include <gtest/gtest.h>

#include "common/pubsub/messages.h"
#include "ego/ego_run.h"
#include "tests/ego/ego_protocol_fixture.h"

namespace actformer::ego {
namespace {

using Fate = InterceptedPartner::Fate;

TEST(ReaskPolicy, DueWhenLostOrAfterTheWaitAndOnlyWhileTheDeadlineAllows) {
  ReaskPolicy policy({}, 100);  // unmeasured: an answer takes 25 ms, the wait is twice that
  using V = ReaskPolicy::Verdict;
  EXPECT_EQ(policy.decide(2, false, 10, 90, 0), V::kNotDue);
  EXPECT_EQ(policy.decide(2, true, 0, 90, 0), V::kReask) << "a lost part need not wait";
  EXPECT_EQ(policy.decide(2, false, 50, 50, 0), V::kReask) << "waited twice the answer time";
  EXPECT_EQ(policy.decide(2, true, 0, 20, 0), V::kTooLate) << "20 ms left, an answer takes 25";
  EXPECT_EQ(policy.decide(2, true, 0, 90, 2), V::kExhausted);
  policy.answered(2, 8);  // mean 8, deviation 4: the wait is 8 + 4 x 4
  EXPECT_DOUBLE_EQ(policy.wait_ms(2), 24.0);
  policy.answered(2, 16);  // deviation 3/4 x 4 + 1/4 x 8 = 5, then mean 7/8 x 8 + 1/8 x 16 = 9
  EXPECT_DOUBLE_EQ(*policy.measured_ms(2), 9.0);
  EXPECT_DOUBLE_EQ(policy.wait_ms(2), 29.0);
  EXPECT_EQ(policy.decide(2, false, 28, 90, 0), V::kNotDue);
  EXPECT_EQ(policy.decide(2, false, 29, 90, 0), V::kReask);
  EXPECT_EQ(policy.decide(2, true, 0, 10, 0), V::kReask) << "10 ms left, a measured answer takes 9";
  for (int i = 0; i < 40; ++i) policy.answered(2, 10);  // steady answers: the deviation fades, twice the mean remains
  EXPECT_NEAR(policy.wait_ms(2), 20.0, 0.1);
  EXPECT_FALSE(policy.measured_ms(1));
  ReaskPolicy never({0}, 100);
  EXPECT_EQ(never.decide(2, true, 0, 90, 0), V::kExhausted);
}

// Counts the partner samples each frame fused.
struct SampleCounter final : FrameObserver {
  void on_frame(const FrameResult& result, config::FrameRecord&) override { fused = result.frame.samples.size(); }
  std::size_t fused = 0;
};

class Reask : public EgoProtocol {
 protected:
  void SetUp() override {
    EgoProtocol::SetUp();
    remake_ego(base_options());
    a1_ = make_agent(agent1_bus_, 1);
    a2_.emplace(*this, hub_, 2);
    private_hubs_.push_back(a2_->private_hub);
    requests_.emplace(*watch_.subscribe(pubsub::topics::query_request_for(2), [this](const msg::QueryRequest& q, const pubsub::SampleInfo&) {
      asks_.push_back({q.attempt(), q.cameras().size(), now_ns_});
    }));
  }
  void TearDown() override { ego_.reset(); }  // before its bus goes

  void remake_ego(EgoOptions options) {
    options.observers.push_back(counter_);
    ego_.reset();
    bus_.emplace("ego_0", hub_);
    ego_ = make_ego(*bus_, options);
    ASSERT_TRUE(ego_);
  }

  // Cameras asked of both partners: what a complete frame fuses.
  std::size_t asked_of_both() const { return partner(1).cameras_asked() + partner(2).cameras_asked(); }
  // Loses the part of `camera` of the first ask (attempt 0) of each frame: the first time that camera is seen per request.
  std::function<Fate(const msg::FeatureResponse&)> first_time(uint32_t camera_index_or_last, Fate fate) {
    return [this, camera_index_or_last, fate](const msg::FeatureResponse& r) {
      const bool first_ask = first_request_.emplace(r.frame_id(), r.request_id()).first->second == r.request_id();
      const uint32_t target = camera_index_or_last == kLast ? r.parts() - 1 : camera_index_or_last;
      return first_ask && r.part() == target ? fate : Fate::kForward;
    };
  }

  struct SeenAsk {
    uint32_t attempt;
    std::size_t cameras;
    int64_t at_ns;
  };
  static constexpr uint32_t kLast = 1000;
  std::shared_ptr<SampleCounter> counter_ = std::make_shared<SampleCounter>();
  std::optional<pubsub::InProcessBus> bus_;
  pubsub::InProcessBus watch_{"watch", hub_};
  std::unique_ptr<agent::AgentNode> a1_;
  std::optional<InterceptedPartner> a2_;
  std::optional<pubsub::Subscription> requests_;
  std::vector<SeenAsk> asks_;
  std::map<uint64_t, uint64_t> first_request_;  // frame -> request id of its first ask
};

TEST_F(Reask, ADroppedCameraIsAskedForAgainAndRecovered) {
  a2_->fate = first_time(1, Fate::kDrop);
  const double ms = run_frame();
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "ok") << "the dropped camera was not recovered";
  // The later parts arrived, so the stream said part 1 was lost: asked again at once.
  EXPECT_LE(ms, 1.0);
  ASSERT_EQ(asks_.size(), 2u);
  EXPECT_EQ(asks_[1].attempt, 1u);
  EXPECT_EQ(asks_[1].cameras, 1u) << "a re-ask names only the missing camera";
  EXPECT_EQ(partner(2).reasks(), 1u);
  EXPECT_EQ(partner(2).parts_recovered(), 1u);
  EXPECT_EQ(partner(2).cameras_received(), partner(2).cameras_asked());
  EXPECT_EQ(counter_->fused, asked_of_both());
  EXPECT_EQ(ego_->counters().recovery.reasks, 1u);
  EXPECT_EQ(ego_->counters().recovery.parts_recovered, 1u);
  const nlohmann::json stats = ego_stats(*ego_);
  EXPECT_EQ(stats["recovery"]["reasks"], 1);
  EXPECT_EQ(stats["recovery"]["parts_recovered"], 1);
  EXPECT_EQ(stats["recovery"]["duplicate_parts"], 0);
}

TEST_F(Reask, ACorruptPartIsDroppedOnItsChecksumAndRecovered) {
  const uint64_t corrupt_before = pubsub::type_support<msg::FeatureResponse>().corrupt_samples();
  a2_->fate = first_time(0, Fate::kCorrupt);
  run_frame();
  EXPECT_EQ(pubsub::type_support<msg::FeatureResponse>().corrupt_samples() - corrupt_before, 1u) << "the checksum did not catch it";
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_EQ(partner(2).parts_recovered(), 1u);
  EXPECT_EQ(counter_->fused, asked_of_both());
}

TEST_F(Reask, ALostLastPartIsAskedForAfterTheWait) {
  // Nothing says the last part is lost: the ego waits twice the partner's
  // answer time (unmeasured on the first frame: a quarter of the 80 ms
  // deadline), then asks again.
  a2_->fate = first_time(kLast, Fate::kDrop);
  double ms = run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_GE(ms, 40.0);
  EXPECT_LT(ms, 80.0);
  a2_->fate = nullptr;
  run_frame();  // a clean answer: agent 2's answer time is measured (under 1 ms here)
  a2_->fate = first_time(kLast, Fate::kDrop);
  ms = run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_GE(ms, 5.0) << "the wait has a floor";
  EXPECT_LT(ms, 10.0) << "a measured answer time should shorten the wait";
}

TEST_F(Reask, ALostRequestIsAskedAgainWhole) {
  bool lost_one = false;
  a2_->pass_request = [&](const msg::QueryRequest& q) { return q.attempt() > 0 || std::exchange(lost_one, true); };
  run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  ASSERT_EQ(asks_.size(), 2u);
  EXPECT_EQ(asks_[1].cameras, asks_[0].cameras);
  EXPECT_EQ(partner(2).parts_recovered(), partner(2).cameras_asked());
}

TEST_F(Reask, ADuplicatePartIsIgnoredAndCounted) {
  a2_->fate = first_time(2, Fate::kDuplicate);
  run_frame();
  ASSERT_GE(partner(2).cameras_asked(), 3u);
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_EQ(partner(2).duplicate_parts(), 1u);
  EXPECT_EQ(partner(2).reasks(), 0u);
  EXPECT_EQ(counter_->fused, asked_of_both()) << "a duplicate was fused";
  EXPECT_EQ(ego_->counters().recovery.duplicate_parts, 1u);
  EXPECT_EQ(ego_stats(*ego_)["recovery"]["duplicate_parts"], 1);
}

TEST_F(Reask, APartnerStillMissingACameraIsPartialAndNothingIsAskedPastTheDeadline) {
  std::optional<uint32_t> victim;  // the camera of the first ask's part 1: it never gets through
  a2_->fate = [&](const msg::FeatureResponse& r) {
    if (r.cameras().empty()) return Fate::kForward;
    if (!victim && r.part() == 1) victim = r.cameras()[0].camera_id();
    return r.cameras()[0].camera_id() == victim ? Fate::kDrop : Fate::kForward;
  };
  const int64_t start = now_ns_;
  const double ms = run_frame();
  ASSERT_GT(partner(2).cameras_asked(), 1u);
  EXPECT_EQ(outcome_of(1), "ok");
  EXPECT_EQ(outcome_of(2), "partial");
  EXPECT_EQ(partner(2).reasks(), 2u) << "two re-asks at most";
  EXPECT_EQ(partner(2).cameras_received(), partner(2).cameras_asked() - 1);
  EXPECT_EQ(counter_->fused, asked_of_both() - 1) << "the cameras that arrived are fused";
  EXPECT_NEAR(ms, 80.0, 1.0) << "settled at the deadline";
  ASSERT_EQ(asks_.size(), 3u);
  for (const SeenAsk& a : asks_) EXPECT_LT(a.at_ns, start + 80'000'000) << "attempt " << a.attempt << " written past the deadline";
  EXPECT_EQ(ego_->counters().recovery.partial_partners, 1u);
  EXPECT_EQ(ego_->counters().recovery.reasks_exhausted, 1u);
  EXPECT_EQ(ego_->counters().frame_outcomes.at("partial"), 1u);
  for (int i = 0; i < 20; ++i) {  // the frame is over: nothing more is asked
    now_ns_ += 10'000'000;
    ego_->tick();
    hub_->drain();
  }
  EXPECT_EQ(asks_.size(), 3u);
}

TEST_F(Reask, NoReaskWhenTheDeadlineLeavesNoRoomForAnAnswer) {
  EgoOptions options = base_options();
  options.reask.unmeasured_fraction = 1.5;  // an answer "takes" 120 ms, more than the whole 80 ms deadline
  remake_ego(options);
  a2_->fate = first_time(1, Fate::kDrop);  // known lost at once
  run_frame();
  EXPECT_EQ(outcome_of(2), "partial");
  EXPECT_EQ(asks_.size(), 1u) << "a re-ask was sent that could not be answered in time";
  EXPECT_EQ(partner(2).reasks(), 0u);
  EXPECT_EQ(ego_->counters().recovery.reasks_too_late, 1u);
  EXPECT_EQ(counter_->fused, asked_of_both() - 1);
  // The same loss with room left (an answer "takes" 48 of the 80 ms) is recovered.
  options.reask.unmeasured_fraction = 0.6;
  remake_ego(options);
  asks_.clear();
  a2_->fate = first_time(1, Fate::kDrop);
  run_frame();
  EXPECT_EQ(outcome_of(2), "ok");
  EXPECT_EQ(asks_.size(), 2u);
}

}  // namespace
}  // namespace actformer::ego
