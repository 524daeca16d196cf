#include "sim_harness/world_server/start_gate.h"

#include <algorithm>
#include <thread>

namespace actformer::sim {
namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool bad_name(const std::string& name) { return name.empty() || name.size() > StartGate::kMaxName; }

// "TOPIC WRITER -> READER" for a path of `node`'s report.
std::string path_name(const std::string& node, const msg::FramePath& path) {
  const std::string& writer = path.outgoing() ? node : path.peer();
  const std::string& reader = path.outgoing() ? path.peer() : node;
  return path.topic() + " " + writer + " -> " + reader;
}

}  // namespace

Status StartGate::accept(const msg::NodeReady& report, const std::string& source) {
  if (!contains(expected_, source)) return Status::ok();  // another run's node, or a monitor: not ours to wait for
  Status verdict = Status::ok();
  if (report.node() != source) {
    verdict = Status::invalid_argument("a NodeReady naming '" + report.node() + "' was written by '" + source + "'");
  } else if (report.paths().size() > kMaxPaths) {
    verdict = Status::invalid_argument("a NodeReady from '" + source + "' with " + std::to_string(report.paths().size()) + " paths");
  } else if (std::any_of(report.paths().begin(), report.paths().end(),
                         [](const msg::FramePath& p) { return bad_name(p.topic()) || bad_name(p.peer()); })) {
    verdict = Status::invalid_argument("a NodeReady from '" + source + "' with an empty or overlong topic or peer name");
  }
  std::lock_guard lock(mutex_);
  if (!verdict.is_ok()) {
    ++refused_;
    return verdict;
  }
  reports_[source] = report;
  return verdict;
}

std::vector<std::string> StartGate::duplicates(const WorldEnds& world) const {
  std::vector<std::string> twice;
  const auto readers = world.find(pubsub::topics::kWorldState.name);
  if (readers == world.end()) return twice;
  for (const std::string& node : expected_) {
    if (std::count(readers->second.begin(), readers->second.end(), node) > 1) twice.push_back(node);
  }
  return twice;
}

std::vector<std::string> StartGate::gaps(const WorldEnds& world) const {
  const auto matched_by_world = [&world](const std::string& topic, const std::string& node) {
    const auto it = world.find(topic);
    return it != world.end() && contains(it->second, node);
  };
  std::vector<std::string> gaps;
  for (const std::string& node : duplicates(world)) gaps.push_back(node + ": more than one node of this name (one id started twice?)");
  std::lock_guard lock(mutex_);
  for (const std::string& node : expected_) {
    if (!matched_by_world(pubsub::topics::kWorldState.name, node)) {
      gaps.push_back("WorldState world -> " + node + ": not matched at world");
    }
    if (!pubsub::reports_frame_paths(node)) continue;
    const auto report = reports_.find(node);
    if (report == reports_.end()) {
      gaps.push_back(node + ": no NodeReady report yet");
      continue;
    }
    gaps_of_report(report->second, world, gaps);
  }
  // A node's WorldState path at the world's end is named twice: by the
  // world's own check and by the node's report.
  std::vector<std::string> once;
  for (std::string& gap : gaps) {
    if (!contains(once, gap)) once.push_back(std::move(gap));
  }
  return once;
}

void StartGate::gaps_of_report(const msg::NodeReady& report, const WorldEnds& world, std::vector<std::string>& gaps) const {
  for (const msg::FramePath& path : report.paths()) {
    if (!path.matched()) gaps.push_back(path_name(report.node(), path) + ": not matched at " + report.node());
    if (path.peer() != pubsub::kWorldNodeName) continue;
    const auto ends = world.find(path.topic());
    if (ends == world.end()) {
      gaps.push_back(path_name(report.node(), path) + ": the world has no endpoint on " + path.topic());
    } else if (!contains(ends->second, report.node())) {
      gaps.push_back(path_name(report.node(), path) + ": not matched at world");
    }
  }
}

std::vector<std::string> StartGate::wait(const std::function<WorldEnds()>& world_ends, std::chrono::duration<double> timeout,
                                         const std::function<bool()>& stop) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout);
  std::vector<std::string> left = gaps(world_ends());
  while (!left.empty() && !stop() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    left = gaps(world_ends());
  }
  return left;
}

uint64_t StartGate::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

}  // namespace actformer::sim
