#include "ego/ego_run.h"

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <spdlog/spdlog.h>

namespace actformer::ego {

void run_until_done(EgoNode& ego, Worker& worker, const RunLimits& limits) {
  std::atomic<bool> finished{false};
  std::atomic<uint64_t> frames_done{0};  // written on the worker, read here
  uint64_t last_frames = 0;
  auto last_progress = std::chrono::steady_clock::now();
  while (!(limits.stop_requested && limits.stop_requested()) && !finished) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    worker.post([&ego, &finished, &frames_done] {
      ego.tick();
      frames_done = ego.counters().frames;
      if (ego.saw_last_frame() && ego.idle()) finished = true;
    });
    const uint64_t frames = frames_done;
    if (frames != last_frames) {
      last_frames = frames;
      last_progress = std::chrono::steady_clock::now();
    } else if (limits.idle_exit_s > 0 &&
               std::chrono::steady_clock::now() - last_progress > std::chrono::duration<double>(limits.idle_exit_s)) {
      spdlog::warn("ego: no frame for {} s, exiting", limits.idle_exit_s);
      break;
    }
  }
  std::promise<void> drained;
  worker.post([&drained] { drained.set_value(); });
  drained.get_future().wait();
  // The world advances (and ends) on FrameDone: make sure the last one arrived.
  if (Status s = ego.flush(std::chrono::seconds(5)); !s.is_ok()) spdlog::warn("ego: {}", s.message());
}

nlohmann::json clock_stats(const PartnerClocks& clocks) {
  nlohmann::json partners = nlohmann::json::object();
  for (const auto& [agent, e] : clocks.estimates()) {
    partners[std::to_string(agent)] = {{"offset_ms", e.offset_ms}, {"uncertainty_ms", e.uncertainty_ms}, {"delay_ms", e.delay_ms},
                                       {"exchanges", e.exchanges}};
  }
  const ClockCounters& c = clocks.counters();
  return {{"partners", partners},
          {"exchanges", {{"used", c.used}, {"unstamped", c.unstamped}, {"out_of_range", c.out_of_range}, {"not_causal", c.not_causal},
                         {"unknown_request", c.unknown_request}, {"too_many_agents", c.too_many_agents}}}};
}

namespace {

nlohmann::json recent_strays(const EgoCounters& c) {
  nlohmann::json out = nlohmann::json::array();
  for (const StrayResponse& s : c.recent_strays) {
    out.push_back({{"agent_id", s.agent_id}, {"frame_id", s.frame_id}, {"ego_frame_id", s.ego_frame_id}, {"arrived_ns", s.arrived_ns}});
  }
  return out;
}

}  // namespace

nlohmann::json ego_stats(const EgoNode& ego) {
  const EgoCounters& c = ego.counters();
  std::map<std::string, uint64_t> both = c.frame_outcomes;
  for (const auto& [name, count] : c.pose_rejections) both[name] += count;
  return {{"frames", c.frames},
          {"frame_outcomes", c.frame_outcomes},
          {"pose_rejections", c.pose_rejections},
          {"partner_outcomes", both},
          {"stray_responses", c.stray_responses},
          {"recent_strays", recent_strays(c)},
          {"parts_after_refusal", c.parts_after_refusal},
          {"recovery",
           {{"reasks", c.recovery.reasks},
            {"parts_recovered", c.recovery.parts_recovered},
            {"duplicate_parts", c.recovery.duplicate_parts},
            {"reasks_too_late", c.recovery.reasks_too_late},
            {"reasks_exhausted", c.recovery.reasks_exhausted},
            {"partial_partners", c.recovery.partial_partners}}},
          {"bad_agent_timing", c.bad_agent_timing},
          {"forged_samples", c.forged_samples.load()},
          {"handler_exceptions", c.handler_exceptions.load()},
          {"clocks", clock_stats(ego.clocks())}};
}

}  // namespace actformer::ego
