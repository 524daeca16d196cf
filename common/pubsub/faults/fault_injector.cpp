#include "common/pubsub/faults/fault_injector.h"

#include <csignal>

#include <spdlog/spdlog.h>

namespace actformer::pubsub {
namespace {

// The seed mixed with the node name (FNV-1a), so that processes given the
// same spec draw different, but reproducible, streams.
uint64_t node_seed(uint64_t seed, const std::string& node_name) {
  uint64_t hash = 1469598103934665603ull ^ seed;
  for (unsigned char c : node_name) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

std::atomic<bool> g_partitioned_by_signal{false};
void on_partition_signal(int signal) { g_partitioned_by_signal = signal == SIGUSR1; }

}  // namespace

void FaultInjector::partition_by_signal(bool partitioned) { g_partitioned_by_signal = partitioned; }

FaultInjector::FaultInjector(FaultSpec spec, std::string node_name, Clock::time_point start)
    : spec_(std::move(spec)), node_name_(std::move(node_name)), start_(start), random_(node_seed(spec_.seed, node_name_)) {
  if (spec_.signals) {
    std::signal(SIGUSR1, on_partition_signal);
    std::signal(SIGUSR2, on_partition_signal);
  }
}

bool FaultInjector::partitioned(Clock::time_point now) {
  const bool by_signal = spec_.signals && g_partitioned_by_signal;
  if (spec_.partition_s <= 0 && !spec_.signals) return false;
  const double t = std::chrono::duration<double>(now - start_).count();
  const bool in_window = spec_.partition_s > 0 && t >= spec_.partition_at_s && t < spec_.partition_at_s + spec_.partition_s;
  const int phase = by_signal || in_window ? 1 : partition_phase_ == 1 ? 2 : partition_phase_;
  if (phase != partition_phase_) {
    spdlog::warn("faults[{}]: partition {} at {:.2f} s", node_name_, phase == 1 ? "begins" : "heals", t);
    partition_phase_ = phase;
  }
  return phase == 1;
}

FaultInjector::Verdict FaultInjector::on_receive(const uint8_t* datagram, std::size_t size, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  ++counts_.received;
  Verdict verdict;
  if (!aimed_at(datagram, size)) {
    ++counts_.spared;
    return verdict;
  }
  if (partitioned(now)) {
    ++counts_.partitioned_in;
    verdict.drop = true;
    return verdict;
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (spec_.drop > 0 && unit(random_) < spec_.drop) {
    ++counts_.dropped;
    verdict.drop = true;
    return verdict;
  }
  if (spec_.corrupt_any > 0 && size > 0 && unit(random_) < spec_.corrupt_any) {
    verdict.corrupt_at = std::uniform_int_distribution<std::size_t>(0, size - 1)(random_);
  } else if (spec_.corrupt > 0 && unit(random_) < spec_.corrupt) {
    verdict.corrupt_at = pick_payload_byte(user_payload_ranges(datagram, size));
  }
  if (verdict.corrupt_at != SIZE_MAX) {
    ++counts_.corrupted;
    verdict.corrupt_xor = static_cast<uint8_t>(std::uniform_int_distribution<int>(1, 255)(random_));
  }
  if (spec_.dup > 0 && unit(random_) < spec_.dup) {
    ++counts_.duplicated;
    verdict.duplicate = true;
  }
  const double delay_ms = spec_.delay_ms + (spec_.jitter_ms > 0 ? unit(random_) * spec_.jitter_ms : 0.0);
  if (delay_ms > 0) {
    ++counts_.delayed;
    verdict.delay = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(delay_ms));
  }
  return verdict;
}

bool FaultInjector::aimed_at(const uint8_t* datagram, std::size_t size) {
  if (spec_.from.empty()) return true;
  if (auto announced = announced_participant(datagram, size)) {
    if (sender_names_.size() < kMaxKnownSenders || sender_names_.count(announced->prefix)) {
      sender_names_[announced->prefix] = announced->name;
    }
  }
  const auto sender = rtps_sender(datagram, size);
  if (!sender) return false;
  const auto name = sender_names_.find(*sender);
  return name != sender_names_.end() && spec_.hits_datagrams_of(name->second);
}

std::size_t FaultInjector::pick_payload_byte(const std::vector<ByteRange>& ranges) {
  std::size_t total = 0;
  for (const ByteRange& r : ranges) total += r.end - r.begin;
  if (total == 0) return SIZE_MAX;
  std::size_t k = std::uniform_int_distribution<std::size_t>(0, total - 1)(random_);
  for (const ByteRange& r : ranges) {
    if (k < r.end - r.begin) return r.begin + k;
    k -= r.end - r.begin;
  }
  return SIZE_MAX;
}

bool FaultInjector::blocks_send(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  ++counts_.sent;
  if (!spec_.from.empty() || !partitioned(now)) return false;
  ++counts_.partitioned_out;
  return true;
}

void FaultInjector::count_delay_overflow() {
  std::lock_guard lock(mutex_);
  ++counts_.delay_overflow;
}

FaultCounts FaultInjector::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

std::string FaultInjector::summary() const {
  const FaultCounts c = counts();
  return fmt::format("faults[{}] {}: received {}, dropped {}, corrupted {}, duplicated {}, delayed {}, "
                     "partition swallowed {} in / {} out of {} sent, delay-line overflow {}, other senders spared {}",
                     node_name_, spec_.to_string(), c.received, c.dropped, c.corrupted, c.duplicated, c.delayed,
                     c.partitioned_in, c.partitioned_out, c.sent, c.delay_overflow, c.spared);
}

}  // namespace actformer::pubsub
