// EgoNode's collection of the partners' answers within a frame (docs/WIRE.md,
// "Recovery within the frame"): each part checked and decoded on its own,
// duplicates ignored, missing cameras asked for again (reask_policy.h), and
// each partner settled at the end of the frame (ok, partial, timeout,
// rejected, error). The frame state machine is in ego_node.cpp.

#include <spdlog/spdlog.h>

#include "common/core/stopwatch.h"
#include "common/protocol/messages_io.h"
#include "ego/ego_node.h"
#include "ego/response_decoder.h"

namespace actformer::ego {

void EgoNode::maybe_reask(uint32_t agent, FrameState& f) {
  PartnerAnswer& answer = f.pending.at(agent).answer;
  if (answer.reasks_stopped || answer.asks.empty() || answer.complete()) return;
  const int64_t t = now();
  const double remaining_ms = ms_between(t, answers_deadline_ns(f));
  switch (reask_.decide(agent, answer.lost_now(), ms_between(answer.asks.back().sent_ns, t), remaining_ms, answer.reasks())) {
    case ReaskPolicy::Verdict::kNotDue: return;
    case ReaskPolicy::Verdict::kExhausted:
      ++counters_.recovery.reasks_exhausted;
      answer.reasks_stopped = true;
      return;
    case ReaskPolicy::Verdict::kTooLate:
      ++counters_.recovery.reasks_too_late;
      answer.reasks_stopped = true;  // the time left only shrinks
      return;
    case ReaskPolicy::Verdict::kReask: break;
  }
  const PendingRequest& pending = f.pending.at(agent);
  std::map<uint32_t, std::vector<uint32_t>> cells;
  for (uint32_t camera : answer.missing()) {
    // Whole maps: the camera listed without cells; sampled: its kept cells, as first asked.
    cells[camera] = pending.whole_maps ? std::vector<uint32_t>{} : f.selections[pending.selection_of_camera.at(camera)].kept_cells;
  }
  const uint32_t attempt = answer.reasks() + 1;
  if (counters_.recovery.reasks < 10 || counters_.recovery.reasks % 1000 == 0) {
    spdlog::info("ego: frame {}: asking agent {} again for {} of {} cameras (attempt {}, {:.0f} ms left)", f.tick.frame_id, agent,
                 cells.size(), answer.wanted.size(), attempt, remaining_ms);
  }
  ++counters_.recovery.reasks;
  write_ask(agent, f, cells, attempt, remaining_ms);
}

void EgoNode::note_stray(const msg::FeatureResponse& response, int64_t arrived_ns) {
  ++counters_.stray_responses;
  counters_.recent_strays.push_back({response.agent_id(), response.frame_id(), frame_ ? frame_->tick.frame_id : 0, arrived_ns});
  if (counters_.recent_strays.size() > kRecentStrays) counters_.recent_strays.pop_front();
}

void EgoNode::accept_response(const msg::FeatureResponse& response, int64_t arrived_ns) {
  // Any answer to a request of this run is a clock exchange, late ones too
  // (the first part of each request; PartnerClocks ignores the others).
  clocks_.answered(response.agent_id(), response.request_id(), response.request_sent_stamp_ns(), response.request_received_stamp_ns(),
                   response.sent_stamp_ns(), arrived_ns);
  if (!frame_ || frame_->stage != FrameState::Stage::kWaitResponses) return note_stray(response, arrived_ns);
  FrameState& f = *frame_;
  const uint32_t agent = response.agent_id();
  const auto pending = f.pending.find(agent);
  Ask* ask = pending == f.pending.end() ? nullptr : pending->second.answer.ask_of(response.request_id());
  if (ask == nullptr) return note_stray(response, arrived_ns);  // not a request of this frame
  const auto settled = f.outcome.find(agent);
  if (settled != f.outcome.end() && settled->second.kind != config::OUTCOME_OK) {
    ++counters_.parts_after_refusal;  // the partner was rejected, or answered with an error, already
    return;
  }
  PartnerAnswer& answer = pending->second.answer;
  const int64_t received = now();
  if (!plausible_timing(response.timing())) ++counters_.bad_agent_timing;
  else if (!f.agent_timing.count(agent)) f.agent_timing[agent] = response.timing();
  if (response.status() != msg::RESPONSE_OK) {
    if (ask->attempt == 0 && settled == f.outcome.end()) f.outcome[agent] = {config::OUTCOME_ERROR, protocol::response_status_name(response.status())};
    else answer.reasks_stopped = true;  // a re-ask refused (its frame evicted, say): what is held stays
  } else if (Status checked = check_part(response, f, *ask, f.poses.at(agent), options_.ego_id); !checked.is_ok()) {
    reject_partner(agent, f, response, checked);
  } else {
    const msg::CameraFeatures& camera = response.cameras()[0];
    PartnerAnswer::saw_part(*ask, response.part(), response.parts());
    if (answer.duplicate(camera.camera_id())) {
      ++counters_.recovery.duplicate_parts;
    } else if (auto samples = decode_camera(camera, f, pending->second, f.poses.at(agent), options_.grid, *model_of(f.poses.at(agent)));
               !samples.is_ok()) {
      reject_partner(agent, f, response, samples.status());
    } else {
      answer.take(*ask, camera.camera_id(), std::move(samples).value(), camera_feature_bytes(camera), received);
      counters_.recovery.parts_recovered += ask->attempt > 0 ? 1 : 0;
      if (answer.complete() && !f.outcome.count(agent)) {
        f.outcome[agent] = {config::OUTCOME_OK, {}};
        f.latency_ms[agent] = ms_between(pending->second.sent_ns(), received);
        if (answer.reasks() == 0) {  // a clean answer measures the link; a recovered one would understate it
          reask_.answered(agent, f.latency_ms[agent]);
          const auto timing = f.agent_timing.find(agent);
          const double agent_ms = timing == f.agent_timing.end() ? 0.0 : timing->second.queue_ms() + timing->second.serve_ms();
          budget_.on_response(agent, answer.held_feature_bytes, f.latency_ms[agent] - agent_ms);
        }
      }
    }
  }
  f.decode_ms[agent] += ms_between(received, now());
  advance();
}

void EgoNode::reject_partner(uint32_t agent, FrameState& f, const msg::FeatureResponse& part, const Status& why) {
  const std::string& text = why.message();  // "reason" or "reason: detail"
  f.outcome[agent] = {config::OUTCOME_REJECTED, text.substr(0, text.find(':'))};
  f.pending.at(agent).answer.held.clear();  // nothing of a rejected partner is fused
  spdlog::warn("ego: part {} of {} of response {} of agent {} for frame {} (response says frame {}) rejected: {}", part.part(),
               part.parts(), part.request_id(), agent, f.tick.frame_id, part.frame_id(), text);
}

void EgoNode::settle_answers(FrameState& f) {
  for (auto& [agent, pending] : f.pending) {
    PartnerAnswer& answer = pending.answer;
    auto outcome = f.outcome.find(agent);
    if (outcome == f.outcome.end()) {
      if (answer.held.empty()) {
        f.outcome[agent] = {config::OUTCOME_TIMEOUT, {}};
        budget_.on_timeout(agent);
        continue;
      }
      // Some cameras by the deadline: fused, each checked on its own; the partner is partial.
      f.outcome[agent] = {config::OUTCOME_PARTIAL, {}};
      f.latency_ms[agent] = ms_between(pending.sent_ns(), answer.last_part_ns);
      ++counters_.recovery.partial_partners;
    } else if (outcome->second.kind != config::OUTCOME_OK) {
      continue;
    }
    for (auto& [camera, samples] : answer.held) f.samples.push_back(std::move(samples));  // ascending camera, partners by id
  }
}

}  // namespace actformer::ego
