#include "sim_harness/world_server/world_loop.h"

#include <chrono>
#include <thread>

#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "sim_harness/world_server/world_progress.h"

namespace actformer::sim {

void wait_at_gate(StartGate& gate, const std::function<WorldEnds()>& world_ends, double timeout_s,
                  const std::function<bool()>& stop) {
  const auto opened = std::chrono::steady_clock::now();
  const std::vector<std::string> gaps = gate.wait(world_ends, std::chrono::duration<double>(timeout_s), stop);
  if (gaps.empty()) {
    spdlog::info("every frame path matched after {:.2f} s", std::chrono::duration<double>(std::chrono::steady_clock::now() - opened).count());
  } else if (!(stop && stop())) {
    spdlog::warn("starting after {} s with {} frame paths not matched: {}", timeout_s, gaps.size(), fmt::join(gaps, "; "));
  }
}

int publish_frames(const FrameMaker& make, int frames, double rate_hz, pubsub::Publisher<msg::WorldState>& publisher, DoneTracker& done,
                   const WorldLoopOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto stopped = [&options] { return options.stop && options.stop(); };
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = Clock::now();
  int missed = 0;
  for (int f = static_cast<int>(options.start_frame); f < frames && !stopped(); ++f) {
    auto state = make(static_cast<uint64_t>(f));
    if (!state.is_ok()) {
      spdlog::error("frame {}: {}; the run ends here", f, state.status().message());
      break;
    }
    state->run_id(options.run_id);
    state->last_frame(f + 1 >= frames);
    if (Status s = publisher.write(*state); !s.is_ok()) spdlog::warn("{}", s.to_string());
    if (options.lockstep) {
      const std::vector<uint32_t> late = done.wait(state->frame_id(), options.lockstep_timeout_s, options.stop);
      if (!late.empty() && !stopped()) {
        ++missed;
        std::vector<std::string> names;
        for (uint32_t ego : late) names.push_back(pubsub::ego_node_name(ego));
        spdlog::warn("frame {}: no FrameDone within {} s from {}, moving on", state->frame_id(), options.lockstep_timeout_s, fmt::join(names, ", "));
      }
    } else {
      next += std::chrono::duration_cast<Clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    if (!options.progress_path.empty() && !stopped()) {
      if (Status s = write_world_progress(options.progress_path, {options.run_id, static_cast<uint64_t>(f) + 1}); !s.is_ok()) {
        spdlog::warn("{}", s.message());
      }
    }
    if ((f + 1) % 10 == 0) spdlog::info("frame {}/{}", f + 1, frames);
  }
  return missed;
}

}  // namespace actformer::sim
