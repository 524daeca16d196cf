#include "ego/byte_budget.h"

#include <algorithm>
#include <bit>
#include <tuple>

namespace actformer::ego {

std::size_t pair_cost_bytes(uint8_t ref_valid, int n_ref, int served_channels, std::size_t bytes_per_value) {
  const auto points = static_cast<std::size_t>(std::popcount(ref_valid));
  return points * static_cast<std::size_t>(served_channels) * bytes_per_value + (static_cast<std::size_t>(n_ref) + 7) / 8;
}

namespace {

struct KeptPair {
  float score;
  std::size_t selection, index;
};

// Keeps the highest-scoring of the kept pairs of `selections[i]` for i in
// `which` while their cost fits the budget; `channels_of` gives a
// selection's served channels.
template <class ChannelsOf>
std::size_t keep_best_within(std::vector<CameraSelection>& selections, const std::vector<std::size_t>& which, std::size_t budget_bytes,
                             int n_ref, std::size_t bytes_per_value, ChannelsOf channels_of) {
  std::vector<KeptPair> pairs;
  for (std::size_t s : which) {
    for (std::size_t i = 0; i < selections[s].kept_cells.size(); ++i) pairs.push_back({selections[s].kept_scores[i], s, i});
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const KeptPair& a, const KeptPair& b) { return a.score > b.score; });
  std::map<std::size_t, std::vector<bool>> keep;
  for (std::size_t s : which) keep[s].assign(selections[s].kept_cells.size(), false);
  std::size_t spent = 0;
  for (const KeptPair& p : pairs) {
    const CameraSelection& sel = selections[p.selection];
    const std::size_t cost = pair_cost_bytes(sel.kept_ref_valid[p.index], n_ref, channels_of(sel), bytes_per_value);
    if (spent + cost > budget_bytes) continue;  // a cheaper pair further down may still fit
    spent += cost;
    keep[p.selection][p.index] = true;
  }
  for (auto& [s, flags] : keep) {
    CameraSelection& sel = selections[s];
    std::size_t out = 0;
    for (std::size_t i = 0; i < sel.kept_cells.size(); ++i) {
      if (!flags[i]) continue;
      sel.kept_cells[out] = sel.kept_cells[i];
      sel.kept_scores[out] = sel.kept_scores[i];
      sel.kept_ref_valid[out] = sel.kept_ref_valid[i];
      ++out;
    }
    sel.kept_cells.resize(out);
    sel.kept_scores.resize(out);
    sel.kept_ref_valid.resize(out);
  }
  return spent;
}

int channels_in(const std::map<uint32_t, int>& channels, uint32_t camera_id) {
  const auto it = channels.find(camera_id);
  return it == channels.end() ? 0 : it->second;
}

}  // namespace

std::size_t keep_within_budget(std::vector<CameraSelection>& selections, uint32_t agent, std::size_t budget_bytes, int n_ref,
                               const std::map<uint32_t, int>& served_channels, std::size_t bytes_per_value) {
  std::vector<std::size_t> of_agent;
  for (std::size_t s = 0; s < selections.size(); ++s) {
    if (selections[s].camera.agent_id == agent) of_agent.push_back(s);
  }
  return keep_best_within(selections, of_agent, budget_bytes, n_ref, bytes_per_value,
                          [&](const CameraSelection& sel) { return channels_in(served_channels, sel.camera.camera_id); });
}

std::size_t keep_within_receive_budget(std::vector<CameraSelection>& selections, std::size_t budget_bytes, int n_ref,
                                       const WireChannelsByAgent& served_channels, std::size_t bytes_per_value) {
  std::vector<std::size_t> every(selections.size());
  for (std::size_t s = 0; s < selections.size(); ++s) every[s] = s;
  return keep_best_within(selections, every, budget_bytes, n_ref, bytes_per_value, [&](const CameraSelection& sel) {
    const auto agent = served_channels.find(sel.camera.agent_id);
    return agent == served_channels.end() ? 0 : channels_in(agent->second, sel.camera.camera_id);
  });
}

std::map<uint32_t, int> wire_channels(const msg::AgentPose& pose, msg::FeatureCodec codec, int projection_rank) {
  std::map<uint32_t, int> channels;
  for (const msg::CameraInfo& info : pose.cameras()) {
    channels[info.camera_id()] = codec == msg::CODEC_PROJECTED ? projection_rank : static_cast<int>(info.feature_dim());
  }
  return channels;
}

std::size_t LinkBudget::budget_for(uint32_t agent) const {
  if (options_.fixed_bytes > 0) return options_.fixed_bytes;
  if (!options_.automatic) return 0;
  const auto it = budget_.find(agent);
  return static_cast<std::size_t>(it == budget_.end() ? static_cast<double>(options_.initial_bytes) : it->second);
}

void LinkBudget::set(uint32_t agent, double bytes) {
  const double current = static_cast<double>(budget_for(agent));
  budget_[agent] = std::max(static_cast<double>(options_.min_bytes), std::clamp(bytes, current / 2, current * 2));
}

void LinkBudget::on_response(uint32_t agent, std::size_t response_bytes, double transfer_ms) {
  if (!options_.automatic || options_.fixed_bytes > 0) return;
  const double rate = static_cast<double>(response_bytes) / std::max(transfer_ms, 0.1);  // bytes per ms
  set(agent, rate * options_.fill * frame_deadline_ms_);
}

void LinkBudget::on_timeout(uint32_t agent) {
  if (!options_.automatic || options_.fixed_bytes > 0) return;
  set(agent, static_cast<double>(budget_for(agent)) / 2);
}

}  // namespace actformer::ego
