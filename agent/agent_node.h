#pragma once
// The partner process's logic, on any Bus: on each WorldState it renders its
// cameras, runs the backbone, keeps the frame in its ring and publishes its
// AgentPose; it answers the QueryRequests on its own request topic with
// FeatureResponses on the requesting ego's topic. Serves any number of egos.
//
// With threaded = false (in-process tests) handlers run inside the bus
// callbacks; with threaded = true perception runs on a keep-latest worker
// (a slow agent skips frames) and requests on a FIFO worker, so neither
// blocks the transport or the other.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>

#include "actformer/config/scenario.pb.h"
#include "agent/backbone.h"
#include "agent/frame_ring.h"
#include "agent/request_server.h"
#include "common/core/worker.h"
#include "common/pubsub/bus.h"
#include "common/pubsub/messages.h"
#include "sim_harness/render/scene_renderer.h"

namespace actformer::agent {

struct AgentOptions {
  uint32_t agent_id = 1;
  config::Scenario scenario;
  std::size_t ring_frames = 4;
  std::vector<uint32_t> egos = {0};  // response writers made up front (others on first request)
  bool threaded = false;
};

struct AgentCounters {
  std::atomic<uint64_t> frames{0};
  std::atomic<uint64_t> frames_skipped{0};
  std::atomic<uint64_t> bad_world_states{0};
  std::atomic<uint64_t> requests{0};
};

class AgentNode {
 public:
  static Result<std::unique_ptr<AgentNode>> create(pubsub::Bus& bus, AgentOptions options, std::unique_ptr<Backbone> backbone);
  ~AgentNode();

  void on_world_state(const msg::WorldState& state);
  void on_request(const msg::QueryRequest& request);

  const AgentCounters& counters() const { return counters_; }
  const RequestServer& server() const { return server_; }
  const FrameRing& ring() const { return ring_; }
  // True once a WorldState flagged last_frame was processed.
  bool saw_last_frame() const { return saw_last_frame_; }

 private:
  AgentNode(pubsub::Bus& bus, AgentOptions options, std::unique_ptr<Backbone> backbone, sim::Town town);
  Status open();
  Status check_world_state(const msg::WorldState& state) const;
  msg::AgentPose pose_message(const FrameFeatures& frame) const;
  pubsub::Publisher<msg::FeatureResponse>* response_writer(uint32_t ego_id);

  pubsub::Bus& bus_;
  AgentOptions options_;
  uint64_t digest_;
  std::unique_ptr<Backbone> backbone_;
  sim::Town town_;
  sim::SceneRenderer renderer_;
  std::vector<geometry::PinholeCamera> rig_;
  std::vector<std::string> camera_names_;
  FrameRing ring_;
  RequestServer server_;
  AgentCounters counters_;
  std::atomic<bool> saw_last_frame_{false};

  std::optional<pubsub::Publisher<msg::AgentPose>> pose_writer_;
  std::mutex response_mutex_;
  std::map<uint32_t, std::unique_ptr<pubsub::Publisher<msg::FeatureResponse>>> response_writers_;
  std::unique_ptr<Worker> perception_, serving_;
  std::optional<pubsub::Subscription> world_sub_, request_sub_;  // last: stop callbacks first
};

}  // namespace actformer::agent
