#include "common/pubsub/frame_path_report.h"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace actformer::pubsub {

Result<std::unique_ptr<FramePathReport>> FramePathReport::create(Bus& bus) {
  auto writer = bus.publisher(topics::kNodeReady);
  if (!writer.is_ok()) return writer.status();
  return std::unique_ptr<FramePathReport>(new FramePathReport(bus, std::move(writer).value()));
}

FramePathReport::~FramePathReport() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FramePathReport::reads(const std::string& topic, const std::string& peer, MatchProbe probe) {
  std::lock_guard lock(mutex_);
  paths_.push_back({topic, peer, false, std::move(probe)});
}

void FramePathReport::writes(const std::string& topic, const std::string& peer, MatchProbe probe) {
  std::lock_guard lock(mutex_);
  paths_.push_back({topic, peer, true, std::move(probe)});
}

msg::NodeReady FramePathReport::current() const {
  msg::NodeReady report;
  report.node(bus_.node_name());
  for (const Path& path : paths_) {
    const std::vector<std::string> matched = path.probe();
    msg::FramePath p;
    p.topic(path.topic);
    p.peer(path.peer);
    p.outgoing(path.outgoing);
    p.matched(std::find(matched.begin(), matched.end(), path.peer) != matched.end());
    report.paths().push_back(std::move(p));
  }
  return report;
}

bool FramePathReport::publish_if_changed(bool always) {
  std::lock_guard lock(mutex_);
  const msg::NodeReady report = current();
  std::vector<bool> matched;
  for (const msg::FramePath& p : report.paths()) matched.push_back(p.matched());
  const bool changed = published_ != matched;
  if (!always && !changed) return false;
  if (Status s = writer_.write(report); !s.is_ok()) {
    spdlog::warn("{}: cannot publish NodeReady: {}", bus_.node_name(), s.to_string());
    return false;
  }
  if (changed) {
    const auto unmatched = std::count(matched.begin(), matched.end(), false);
    spdlog::info("{}: frame paths {} of {} matched", bus_.node_name(), matched.size() - unmatched, matched.size());
  }
  published_ = std::move(matched);
  return true;
}

void FramePathReport::start(std::chrono::milliseconds period, std::chrono::milliseconds refresh) {
  thread_ = std::thread([this, period, refresh] {
    auto last = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      lock.unlock();
      const auto now = std::chrono::steady_clock::now();
      if (publish_if_changed(now - last >= refresh)) last = now;
      lock.lock();
      wake_.wait_for(lock, period, [this] { return stopping_; });
    }
  });
}

}  // namespace actformer::pubsub
