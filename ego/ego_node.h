#pragma once
// The ego's protocol, frame by frame (DESIGN.md sections 1, 4, 5, 7, 8):
//   1. a WorldState arrives: render and encode the ego's own cameras;
//   2. wait for every partner's AgentPose of that frame, up to pose_deadline;
//   3. select (mode: single, all_hit, active, feature_map);
//   4. send one QueryRequest per partner;
//   5. collect FeatureResponses until frame_deadline (from the requests);
//   6. fuse what arrived (PSA), detect, publish Detections and FrameDone,
//      evaluate against the ground truth and write a FrameRecord.
// Late, missing, erroring and rejected partners are counted by reason; a
// dead partner costs at most the deadlines. Every response is validated
// before use: request id, agent, frame, requested cameras only, validity
// bitmap equal to the ego's own projection, payload sizes, finite values.
//
// The node is a state machine driven by on_* events and tick(now); all
// calls must come from one thread (EgoRunner or a test). Time comes from
// the clock in the options, so tests can drive deadlines by hand.

#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "actformer/config/record.pb.h"
#include "agent/backbone.h"
#include "common/features/feature_model.h"
#include "common/pubsub/bus.h"
#include "common/pubsub/messages.h"
#include "ego/evaluation.h"
#include "ego/psa_fusion.h"
#include "ego/selection.h"
#include "sim_harness/render/scene_renderer.h"

namespace actformer::ego {

enum class Mode { kSingle, kAllHit, kActive, kFeatureMap };
const char* mode_name(Mode mode);
Result<Mode> parse_mode(const std::string& name);

struct EgoOptions {
  uint32_t ego_id = 0;
  config::Scenario scenario;
  features::FeatureModel model;
  Mode mode = Mode::kActive;
  double eps = 0.01;
  msg::FeatureCodec codec = msg::CODEC_FP16;
  double pose_deadline_ms = 150;
  double frame_deadline_ms = 150;
  std::optional<selection::ActiveMlp> mlp;  // trained weights; the geometric prior otherwise
  double reliable_range_m = 15;  // beyond this the ego's own centre estimates are too coarse (see the sweep in the issue note)
  int max_partner_cameras_per_cell = 2;  // active mode: ask at most this many partner cameras per cell
  std::string record_path;   // empty: no records
  std::string picture_dir;   // empty: no pictures
  int picture_every = 10;    // frames
  std::function<int64_t()> now_ns;  // default: steady clock
  // Runs a bus event on the node's thread; default: inline (tests).
  std::function<void(std::function<void()>)> dispatch;
};

// Why a partner contributed nothing (or something) to a frame.
struct EgoCounters {
  uint64_t frames = 0;
  std::map<std::string, uint64_t> partner_outcomes;  // "ok", "timeout", "no_pose", "rejected:...", "error:..."
  uint64_t stray_responses = 0;  // unknown request id or late
};

class EgoNode {
 public:
  static Result<std::unique_ptr<EgoNode>> create(pubsub::Bus& bus, EgoOptions options, std::unique_ptr<agent::Backbone> backbone);
  ~EgoNode();

  void on_world_state(const msg::WorldState& state);
  void on_pose(const msg::AgentPose& pose);
  void on_response(const msg::FeatureResponse& response);
  void tick();

  bool idle() const { return !frame_; }
  bool saw_last_frame() const { return saw_last_frame_; }
  const EgoCounters& counters() const { return counters_; }
  const ApEvaluator& evaluator() const { return evaluator_; }
  // The record of the last completed frame.
  const config::FrameRecord& last_record() const { return last_record_; }

 private:
  struct Frame;
  EgoNode(pubsub::Bus& bus, EgoOptions options, std::unique_ptr<agent::Backbone> backbone, sim::Town town);
  Status open();
  int64_t now() const { return options_.now_ns(); }
  void advance();
  void select_and_request();
  void finish();
  Status use_response(const msg::FeatureResponse& response);
  pubsub::Publisher<msg::QueryRequest>* request_writer(uint32_t agent);
  std::vector<GroundTruthBox> ground_truth(const Frame& frame) const;
  std::vector<CameraSamples> own_samples(const Frame& frame) const;
  void write_pictures(const Frame& frame, const std::vector<FusedCell>& fused, const std::vector<BevBox>& boxes,
                      const std::vector<GroundTruthBox>& truth) const;

  pubsub::Bus& bus_;
  EgoOptions options_;
  uint64_t digest_;
  std::unique_ptr<agent::Backbone> backbone_;
  sim::Town town_;
  sim::SceneRenderer renderer_;
  std::vector<geometry::PinholeCamera> rig_;
  geometry::BevGridSpec grid_;
  std::vector<uint32_t> partners_;
  std::map<uint32_t, std::map<uint64_t, msg::AgentPose>> poses_;  // agent -> frame -> pose (recent)
  std::unique_ptr<Frame> frame_;
  uint64_t next_request_id_ = 1;
  EgoCounters counters_;
  ApEvaluator evaluator_;
  config::FrameRecord last_record_;
  bool saw_last_frame_ = false;
  std::ofstream records_;

  std::vector<pubsub::Subscription> subscriptions_;
  std::optional<pubsub::Publisher<msg::Detections>> detections_writer_;
  std::optional<pubsub::Publisher<msg::FrameDone>> done_writer_;
  std::map<uint32_t, std::unique_ptr<pubsub::Publisher<msg::QueryRequest>>> request_writers_;
};

}  // namespace actformer::ego
