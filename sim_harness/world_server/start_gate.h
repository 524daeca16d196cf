#pragma once
// What the world waits for before it publishes frame 0: every path a frame
// uses must be matched at both of its ends.
//   - Each expected node's WorldState reader has matched the world's writer
//     (the world's own view).
//   - Each expected ego and agent (pubsub::reports_frame_paths) has sent a
//     NodeReady report (frame_path_report.h) in which every path is matched
//     at its end: poses, requests and responses between the vehicles, seen
//     from both sides because both sides report.
//   - For each path a report shares with the world (WorldState, FrameDone),
//     the world's endpoint on that topic has matched the node's.
//   - No expected name is carried by two nodes (duplicates()).
// Reports of nodes the world does not wait for are ignored. The others are
// validated at the boundary: one that names another node than its writer,
// or exceeds kMaxPaths paths or kMaxName characters a name, is refused and
// counted. One report is kept per expected node (its newest), so memory is
// bounded by the expected set.
// Thread-safe: reports arrive on the transport's thread.

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "common/pubsub/messages.h"

namespace actformer::sim {

// The nodes the world's own endpoints have matched, by topic name.
using WorldEnds = std::map<std::string, std::vector<std::string>>;

class StartGate {
 public:
  static constexpr std::size_t kMaxPaths = 4096;
  static constexpr std::size_t kMaxName = 128;

  explicit StartGate(std::vector<std::string> expected) : expected_(std::move(expected)) {}

  // A report as it arrived from the node named `source` (the writer's
  // authenticated name under DDS-Security).
  Status accept(const msg::NodeReady& report, const std::string& source);
  // What is not matched yet, one line a path ("AgentPose agent_2 -> ego_0:
  // not matched at ego_0"); empty when frame 0 may go.
  std::vector<std::string> gaps(const WorldEnds& world) const;
  // The expected nodes whose name more than one WorldState reader carries:
  // two processes started with one id. The world refuses to run with them.
  std::vector<std::string> duplicates(const WorldEnds& world) const;
  // Checks gaps(world_ends()) every 20 ms until there are none, `stop`
  // says so, or `timeout` has passed; returns the gaps left.
  std::vector<std::string> wait(const std::function<WorldEnds()>& world_ends, std::chrono::duration<double> timeout,
                                const std::function<bool()>& stop) const;
  uint64_t refused() const;

 private:
  void gaps_of_report(const msg::NodeReady& report, const WorldEnds& world, std::vector<std::string>& gaps) const;

  const std::vector<std::string> expected_;
  mutable std::mutex mutex_;
  std::map<std::string, msg::NodeReady> reports_;
  uint64_t refused_ = 0;
};

}  // namespace actformer::sim
