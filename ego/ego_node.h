#pragma once
// The ego's protocol, frame by frame:
//   1. a frame tick arrives: capture the ego's own feature frame from its
//      sensors;
//   2. wait for every partner's AgentPose of that frame, up to pose_deadline;
//   3. select (mode: single, all_hit, active, feature_map);
//   4. send one QueryRequest per partner;
//   5. collect FeatureResponses until frame_deadline (from the requests);
//   6. fuse what arrived (PSA), detect, publish Detections, hand the frame
//      to the observers (grading, records, pictures), publish FrameDone.
// Late, missing, erroring and rejected partners are counted by reason; a
// dead partner costs at most the deadlines. Every pose and response is
// validated before use (pose_table.h, response_decoder.h). The node knows
// no simulator and no ground truth.
//
// A partner whose pose was missing for absent_after_frames frames in a row
// is absent: the ego waits for its pose only absent_wait_fraction of the
// pose deadline, so a dead partner stops costing the whole deadline every
// frame, while one that comes back is heard again as soon as its pose
// arrives within that wait.
//
// A partner whose pose was captured more than max_partner_age_ms before the
// ego's own frame ("stale_pose") or after it ("future_pose") is not asked:
// fusing old features of moving objects costs more AP than it adds. Clocks
// are estimated, not assumed (clock_estimator.h): every request carries
// its send stamp, every response the agent's receive and send stamps, and
// the gate converts the pose's capture stamp into ego time with the
// partner's estimated offset before it measures the age. A partner without
// an estimate yet (its first frames) is gated on the raw stamps with the
// bound widened by max_clock_offset_ms, so its first exchange measures its
// clock; from then on the gate is max_partner_age_ms on the converted
// stamp. An estimate under which the gate refused the partner
// AgeGate::kForgetAfterRefused frames in a row is dropped (its clock may
// have stepped), so the next frame measures it again (age_gate.h).
//
// Recovery within the frame (docs/WIRE.md): a partner answers in parts, one
// per camera, each checked on its own (partner_answer.h). When some
// cameras' parts are missing (lost to a failed crc, or late), the ego asks
// the partner again for just those cameras, with the next attempt number
// and a new request id, while the frame deadline leaves room for an answer,
// at most ReaskOptions::max_reasks times (reask_policy.h). A part for a
// camera already held is ignored and counted. At the deadline a partner
// with some cameras is "partial": the cameras that arrived are fused.
// A partner one of whose parts failed the ego's checks is rejected whole.
//
// No stale traffic: each request writer's Lifespan is the frame deadline,
// so a request still queued or unacknowledged when the ego has given up on
// its frame is dropped by the writer (docs/WIRE.md).
//
// The node is a state machine driven by on_* events and tick(); all calls
// must come from one thread (a worker, or a test). Time comes from the
// clock in the options, so tests can drive deadlines by hand. A handler
// that throws is counted and logged, and the frame in progress is dropped.

#include <atomic>
#include <chrono>
#include <functional>
#include <deque>
#include <map>
#include <set>
#include <memory>
#include <optional>

#include "actformer/config/record.pb.h"
#include "common/features/feature_model.h"
#include "common/pubsub/bus.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/messages.h"
#include "common/vehicle/sensor_source.h"
#include "ego/advertised_model.h"
#include "ego/frame_observer.h"
#include "ego/age_gate.h"
#include "ego/byte_budget.h"
#include "ego/detection_head.h"
#include "ego/clock_estimator.h"
#include "ego/frame_state.h"
#include "ego/mode.h"
#include "ego/pose_table.h"
#include "ego/reask_policy.h"
#include "ego/selector_choice.h"

namespace actformer::ego {


struct EgoOptions {
  uint32_t ego_id = 0;
  std::vector<uint32_t> partners;  // the agent ids to pair with
  geometry::BevGridSpec grid;
  features::FeatureModel model;    // the ego's own features' model; decodes partners that advertise it
  // Further models partners may advertise (AgentPose feature_model_digest);
  // a partner advertising none of these is refused ("feature_model_mismatch").
  std::vector<features::FeatureModel> partner_models;
  Mode mode = config::MODE_ACTIVE;
  SelectorOptions selector;  // active mode: which selector, eps, cameras per cell (selector_choice.h)
  msg::FeatureCodec codec = msg::CODEC_FP16;
  double pose_deadline_ms = 150;
  double frame_deadline_ms = 150;
  double reliable_range_m = kDefaultReliableRangeM;  // the geometric prior's (selection.h)
  // Active mode: the bytes each partner's response may cost (byte_budget.h).
  LinkBudgetOptions budget;
  // Active mode: what all partners' responses of a frame may cost together
  // (0: unlimited), applied after the per-partner budgets (byte_budget.h).
  std::size_t receive_budget_bytes = 0;
  FusionOptions fusion;  // how cars' evidence combines (psa_fusion.h)
  HeadOptions detection;  // the detection head's thresholds and the ego's own footprint (detection_head.h)
  uint64_t pose_window_frames = 8;       // poses further than this from the current frame are refused
  double max_partner_age_ms = 250;        // a partner's capture this much older (or newer) than the ego's is not asked
  double max_clock_offset_ms = 5000;      // without a clock estimate, the age gate's bound is widened by this much
  int absent_after_frames = 3;           // consecutive frames without a pose that make a partner absent
  double absent_wait_fraction = 0.1;     // of pose_deadline_ms, how long to wait for an absent partner's pose
  ReaskOptions reask;                    // asking again for missing cameras within the frame (reask_policy.h)
  std::vector<std::shared_ptr<FrameObserver>> observers;  // run in order on every finished frame
  std::function<int64_t()> now_ns;  // default: steady clock
  // The ego's clock (ns since the Unix epoch) for the clock exchange: the
  // one its capture stamps are on. Default: the system clock.
  std::function<int64_t()> clock_ns;
  // Runs a bus event on the node's thread; default: inline (tests).
  std::function<void(std::function<void()>)> dispatch;
};

// Recovery within the frame, over all partners and frames: re-asks sent,
// parts taken that answered a re-ask, parts ignored because their camera
// was held, re-asks that were due but that the deadline left no room for
// (or past max_reasks), and partners settled partial.
struct RecoveryCounters {
  uint64_t reasks = 0, parts_recovered = 0, duplicate_parts = 0, reasks_too_late = 0, reasks_exhausted = 0, partial_partners = 0;
};

// A response part that came when no frame of the ego wanted it: which
// partner, the frame it answers, the ego's frame then (0: between frames)
// and when it arrived (ego clock, ns).
struct StrayResponse {
  uint32_t agent_id = 0;
  uint64_t frame_id = 0, ego_frame_id = 0;
  int64_t arrived_ns = 0;
};
inline constexpr std::size_t kRecentStrays = 64;

// Why a partner contributed nothing (or something) to a frame.
struct EgoCounters {
  uint64_t frames = 0;
  uint64_t capture_failures = 0;
  uint64_t world_restarts = 0;
  // Per frame and partner, by outcome label (config::outcome_label): "ok",
  // "timeout", "no_pose", "rejected:...", "error:...".
  std::map<std::string, uint64_t> frame_outcomes;
  // Per pose refused, by config::PoseRejection name.
  std::map<std::string, uint64_t> pose_rejections;
  uint64_t stray_responses = 0;  // parts of an unknown request id or late (after their frame)
  std::deque<StrayResponse> recent_strays;  // the newest kRecentStrays of them, oldest first
  uint64_t parts_after_refusal = 0;  // parts of a partner already rejected or refused (error) in the frame: ignored
  RecoveryCounters recovery;
  // Parts whose AgentTiming was not finite times in [0, 1e6] ms: their
  // features are used, the times are left out of the record.
  uint64_t bad_agent_timing = 0;
  // Poses and responses whose writer is not the agent they name (the bus's
  // source; authenticated under DDS-Security), dropped unread.
  std::atomic<uint64_t> forged_samples{0};
  std::atomic<uint64_t> handler_exceptions{0};
};

class EgoNode {
 public:
  static Result<std::unique_ptr<EgoNode>> create(pubsub::Bus& bus, EgoOptions options,
                                                 std::shared_ptr<vehicle::SensorSource> sensors);
  ~EgoNode();

  void on_frame(const vehicle::FrameTick& tick);
  void on_pose(const msg::AgentPose& pose);
  // `arrived_ns`: the ego's clock (options.clock_ns) when it arrived (t3).
  void on_response(const msg::FeatureResponse& response, int64_t arrived_ns);
  void tick();

  bool idle() const { return !frame_; }
  bool saw_last_frame() const { return saw_last_frame_; }
  const EgoCounters& counters() const { return counters_; }
  // The record of the last completed frame (after the observers).
  const config::FrameRecord& last_record() const { return last_record_; }
  // The partners' clock estimates and the exchanges they rest on.
  const PartnerClocks& clocks() const { return clocks_; }
  // Waits until the last FrameDone written was acknowledged by its readers.
  Status flush(std::chrono::milliseconds timeout);
  // Declares the paths every frame uses: from each partner its poses and
  // responses, to it its requests (none in single mode, which asks
  // nobody), and FrameDone to the world.
  void declare_paths(pubsub::FramePathReport& report) const;

 private:
  EgoNode(pubsub::Bus& bus, EgoOptions options, SelectorChoice selector, std::shared_ptr<vehicle::SensorSource> sensors);
  Status open();
  int64_t now() const { return options_.now_ns(); }
  void start_frame(const vehicle::FrameTick& tick);
  void advance();
  void select_and_request();
  std::unique_ptr<Selector> make_selector(FrameState& f) const;
  void apply_budgets(FrameState& f);
  void send_request(uint32_t agent, FrameState& f);
  // The frame's deadline for answers: requests written + frame_deadline_ms.
  int64_t answers_deadline_ns(const FrameState& f) const;
  // Writes one ask to `agent` (attempt 0: the first) for the cameras of
  // `cells` (whole maps: none, every camera; a re-ask: the missing ones).
  void write_ask(uint32_t agent, FrameState& f, const std::map<uint32_t, std::vector<uint32_t>>& cells, uint32_t attempt,
                 double answer_within_ms);
  // Asks `agent` again for its missing cameras if the policy says so (ego_answers.cpp).
  void maybe_reask(uint32_t agent, FrameState& f);
  void accept_response(const msg::FeatureResponse& response, int64_t arrived_ns);
  void note_stray(const msg::FeatureResponse& response, int64_t arrived_ns);
  // A part of `agent` failed the checks: the partner is rejected, nothing of it fused.
  void reject_partner(uint32_t agent, FrameState& f, const msg::FeatureResponse& part, const Status& why);
  // At finish: the outcome of each partner still open, and its held parts into f.samples.
  void settle_answers(FrameState& f);
  void finish();
  void guard(const char* what, const std::function<void()>& handler);
  // True iff the sample naming `agent` came from that agent's node; counts and logs a forgery.
  bool written_by(uint32_t agent, const pubsub::SampleInfo& info, const char* what);
  // The model a pose advertises, if the ego knows it.
  const features::FeatureModel* model_of(const msg::AgentPose& pose) const {
    return advertised_model(pose, options_.model, options_.partner_models);
  }
  pubsub::Publisher<msg::QueryRequest>* request_writer(uint32_t agent);

  pubsub::Bus& bus_;
  EgoOptions options_;
  SelectorChoice selector_;
  std::shared_ptr<vehicle::SensorSource> sensors_;
  PoseTable poses_;
  LinkBudget budget_;
  ReaskPolicy reask_;
  std::optional<QueryTermCache> query_terms_;  // with a learned head
  std::unique_ptr<FrameState> frame_;
  uint64_t next_request_id_ = 1;
  std::map<uint32_t, int> frames_without_pose_;  // per partner, consecutive
  PartnerClocks clocks_;
  AgeGate age_gate_;
  std::set<std::pair<uint32_t, uint64_t>> warned_models_;  // (agent, digest) refusals logged once, at most 256
  EgoCounters counters_;
  config::FrameRecord last_record_;
  bool saw_last_frame_ = false;

  std::optional<pubsub::Publisher<msg::Detections>> detections_writer_;
  std::optional<pubsub::Publisher<msg::FrameDone>> done_writer_;
  std::map<uint32_t, std::unique_ptr<pubsub::Publisher<msg::QueryRequest>>> request_writers_;
  std::vector<pubsub::Subscription> subscriptions_;  // poses, responses; last: stop callbacks first
};

}  // namespace actformer::ego
