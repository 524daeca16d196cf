#pragma once
// When the ego asks a partner again, within the frame, for the cameras whose
// parts it lacks (docs/WIRE.md, "Recovery within the frame").
//
// A re-ask is due when the latest ask's last part arrived and cameras are
// still missing (the stream is ordered: they are lost), or when the latest
// ask has waited out the partner's re-ask wait (the request, or the last
// part, may be lost). The wait follows TCP's retransmission timer (RFC
// 6298) over the partner's answer times, the time from writing a first ask
// to its last part, measured over answers that completed without a
// re-ask: a smoothed mean (1/8 for the newest) and mean deviation (1/4),
// wait = max(min_wait_ms, wait_factor x mean, mean + 4 x deviation), so an
// agent whose answers vary (a loaded machine) is not asked twice for what
// is only slow. Until one is measured, the answer time is
// unmeasured_fraction of the frame deadline and the wait wait_factor times
// that. A due re-ask is sent only while the deadline leaves at least one
// mean answer time for it, and at most max_reasks times per partner and
// frame; otherwise the partner is settled at the deadline with what
// arrived. Per partner, at most max_partners of them (further partners
// stay unmeasured). Not thread-safe: the ego node's thread only.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

namespace actformer::ego {

struct ReaskOptions {
  int max_reasks = 2;                  // re-asks per partner and frame (attempts 1..max_reasks); 0: never re-ask
  double wait_factor = 2.0;            // of the mean answer time: the shortest wait before an incomplete ask is re-asked
  double min_wait_ms = 5.0;
  double unmeasured_fraction = 0.25;   // of the frame deadline: the answer time until one is measured
  std::size_t max_partners = 256;
};

class ReaskPolicy {
 public:
  enum class Verdict { kNotDue, kReask, kTooLate, kExhausted };

  ReaskPolicy(ReaskOptions options, double frame_deadline_ms) : options_(options), frame_deadline_ms_(frame_deadline_ms) {}

  // For a partner missing cameras: `lost` (lost_now()), `waited_ms` since the
  // latest ask, `remaining_ms` until the frame deadline, `reasks` already sent.
  Verdict decide(uint32_t agent, bool lost, double waited_ms, double remaining_ms, uint32_t reasks) const;
  // A first ask of `agent` completed without a re-ask, its last part `ms` after the write.
  void answered(uint32_t agent, double ms);
  // The partner's mean answer time: measured, or the unmeasured default.
  double answer_ms(uint32_t agent) const;
  // How long an incomplete ask of `agent` waits before it is re-asked.
  double wait_ms(uint32_t agent) const;
  std::optional<double> measured_ms(uint32_t agent) const;
  const ReaskOptions& options() const { return options_; }

 private:
  struct AnswerTime {
    double mean_ms, deviation_ms;
  };
  ReaskOptions options_;
  double frame_deadline_ms_;
  std::map<uint32_t, AnswerTime> answer_ms_;
};

}  // namespace actformer::ego
