#pragma once
// The partner's logic, on any Bus and any SensorSource. On each frame tick
// it captures the frame's features from its sensors, keeps them in its
// ring and publishes its AgentPose; it answers the QueryRequests on its own
// request topic with FeatureResponses on the requesting ego's topic. Serves
// any number of egos. It knows nothing of the simulator: what drives the
// ticks and what produces the features is wired in by main().
//
// With threaded = false (in-process tests) handlers run inside the caller;
// with threaded = true perception runs on a keep-latest worker (a slow
// agent skips frames) and requests on a serving thread of their own, from a
// RequestQueue: earliest deadline first over every ego asking, a request
// past its deadline dropped and counted for its ego (EgoServing). Neither
// blocks the transport or the other. A handler that throws is counted and logged; the
// node keeps serving.
//
// Every response carries the clock exchange's stamps (docs/WIRE.md,
// "Clocks"): the request's sent_stamp_ns echoed, the agent's clock
// (options.clock_ns) when the request arrived and when the response was
// written, so the ego can estimate this agent's clock.
//
// Each frame captured is also handed to options.on_captured, if set, after
// its pose is written (a recorder of the partner's own cameras and poses).
//
// An answer is written as one FeatureResponse per camera, in ascending part
// order (response_parts.h, docs/WIRE.md "Recovery within the frame"); a
// re-ask (attempt > 0) is served from the frame ring like the first ask.
//
// No stale traffic (docs/WIRE.md): a request is never answered past its
// deadline (arrival + answer_within_ms): dropped when its turn comes late,
// and the parts of an answer not yet written when the deadline passes are
// not written (none written: counted as expired_unsent). Each ego's
// response writer has that deadline as its Lifespan, so an answer still
// queued or unacknowledged when the ego has given up is dropped by the
// writer.
//
// A request is answered only for a frame this node announced since it
// started (or since the frames last went back, a world restart): an ego asks
// only after it saw the pose. Anything else is a stale replay, for example
// a transient-local request written before this process restarted; it is
// dropped and counted, never answered.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "agent/request_queue.h"
#include "agent/request_server.h"
#include "common/core/stopwatch.h"
#include "common/core/worker.h"
#include "common/pubsub/bus.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/messages.h"
#include "common/vehicle/frame_ring.h"
#include "common/vehicle/sensor_source.h"

namespace actformer::agent {

struct AgentOptions {
  uint32_t agent_id = 1;
  std::size_t ring_frames = 4;
  std::vector<uint32_t> egos = {0};  // response writers made up front (others on first request)
  std::size_t max_egos = 64;         // response writers at most: requests from further egos are dropped, counted
  bool threaded = false;
  // The feature model this agent's features follow, advertised in AgentPose.
  std::string feature_model = "simulated";
  uint64_t feature_model_digest = 0;
  // The agent's clock (ns since the Unix epoch) for the clock exchange; the
  // one its capture stamps are on (vehicle::VehicleClock). Default: the
  // system clock.
  std::function<int64_t()> clock_ns;
  // Called with each frame captured, on the perception thread once its pose
  // is written (a recorder, recording/run/agent_recorder.h). It runs on the
  // node's hot path: it must hand the work off, not do it. Null: none.
  std::function<void(const vehicle::FrameTick&, const vehicle::FrameFeatures&)> on_captured;
};

// What one ego got from this agent: requests received, answered, dropped
// (past their deadline when their turn came, or pushed out of a full
// queue), served but not written because serving ended past the deadline
// (expired_unsent), and how long they waited in the queue before serving
// started. An answer is written in parts, one per camera (response_parts.h):
// parts_written counts them, parts_expired those not written because the
// deadline passed while earlier parts were written. repeats: re-asks
// received (attempt > 0),
// repeats_served: those answered, from the frame ring without capturing
// again.
struct EgoServing {
  uint64_t requests = 0, served = 0, dropped_late = 0, dropped_full = 0, expired_unsent = 0;
  uint64_t parts_written = 0, parts_expired = 0, repeats = 0, repeats_served = 0;
  double wait_ms_total = 0, wait_ms_max = 0;
};

struct AgentCounters {
  std::atomic<uint64_t> frames{0};
  std::atomic<uint64_t> frames_skipped{0};
  std::atomic<uint64_t> capture_failures{0};
  std::atomic<uint64_t> requests{0};
  std::atomic<uint64_t> handler_exceptions{0};
  std::atomic<uint64_t> dropped_unknown_ego{0};  // over max_egos
  std::atomic<uint64_t> stale_requests{0};       // for a frame not announced in this run of frames
};

class AgentNode {
 public:
  static Result<std::unique_ptr<AgentNode>> create(pubsub::Bus& bus, AgentOptions options,
                                                   std::shared_ptr<vehicle::SensorSource> sensors);
  ~AgentNode();

  // Frame f happened: capture, keep, announce (on the perception worker if threaded).
  void on_frame(const vehicle::FrameTick& tick);
  void on_request(const msg::QueryRequest& request);

  const AgentCounters& counters() const { return counters_; }
  const RequestServer& server() const { return server_; }
  const vehicle::FrameRing& ring() const { return ring_; }
  // Per ego (at most max_egos of them), a copy.
  std::map<uint32_t, EgoServing> serving_by_ego() const;
  // Declares the paths every frame uses, for each ego of options.egos: the
  // poses and responses to it, the requests from it.
  void declare_paths(pubsub::FramePathReport& report);
  // True once a tick flagged last_frame was processed.
  bool saw_last_frame() const { return saw_last_frame_; }

 private:
  AgentNode(pubsub::Bus& bus, AgentOptions options, std::shared_ptr<vehicle::SensorSource> sensors);
  Status open();
  void perceive(const vehicle::FrameTick& tick);
  // `received_stamp_ns`: the agent's clock when the request arrived (t1);
  // `deadline`: when its ego stops waiting (RequestQueue::deadline_of).
  void serve(const msg::QueryRequest& request, Stopwatch since_received, int64_t received_stamp_ns,
             RequestQueue::Clock::time_point deadline);
  // Under serving_mutex_: counts an answer not written because serving ended past its deadline.
  void note_expired(const msg::QueryRequest& request);
  void serve_queue();  // the serving thread
  // Under serving_mutex_: the ego's entry, or null past max_egos.
  EgoServing* serving_of(uint32_t ego_id);
  // The response's AgentTiming: the frame's capture times and pose write, the queue and serving times.
  msg::AgentTiming timing_of(uint64_t frame_id, double queue_ms, double serve_ms) const;
  void note_pose_publish(uint64_t frame_id, double ms);
  msg::AgentPose pose_message(const vehicle::FrameFeatures& frame) const;
  void announce(uint64_t frame_id);
  bool announced(uint64_t frame_id) const;
  pubsub::Publisher<msg::FeatureResponse>* response_writer(uint32_t ego_id);
  // The ego's writer with its lifespan set to `lifespan_ms` (0: none), if it changed.
  pubsub::Publisher<msg::FeatureResponse>* response_writer(uint32_t ego_id, uint32_t lifespan_ms);

  pubsub::Bus& bus_;
  AgentOptions options_;
  std::shared_ptr<vehicle::SensorSource> sensors_;
  vehicle::FrameRing ring_;
  RequestServer server_;
  AgentCounters counters_;
  std::atomic<bool> saw_last_frame_{false};
  mutable std::mutex announced_mutex_;
  std::optional<std::pair<uint64_t, uint64_t>> announced_;  // [first, last] frame announced since the frames last went back
  mutable std::mutex pose_publish_mutex_;
  std::map<uint64_t, double> pose_publish_ms_;  // by frame, the last ring_frames frames

  std::optional<pubsub::Publisher<msg::AgentPose>> pose_writer_;
  std::mutex response_mutex_;
  std::map<uint32_t, std::unique_ptr<pubsub::Publisher<msg::FeatureResponse>>> response_writers_;
  std::map<uint32_t, uint32_t> response_lifespan_ms_;  // per ego, the lifespan its writer has
  std::unique_ptr<Worker> perception_;
  RequestQueue queue_;
  std::thread serving_thread_;
  mutable std::mutex serving_mutex_;
  std::map<uint32_t, EgoServing> serving_;
  std::optional<pubsub::Subscription> request_sub_;  // last: stop callbacks first
};

}  // namespace actformer::agent
