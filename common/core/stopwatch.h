#pragma once
// Elapsed wall time on the steady clock, in milliseconds: for the stage
// times that frame records and responses carry.

#include <chrono>
#include <cstdint>

namespace actformer {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  // Milliseconds since construction or the last lap(); restarts the count.
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }
  double elapsed() const { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Milliseconds from one nanosecond stamp to another (negative if `to_ns` is earlier).
inline double ms_between(int64_t from_ns, int64_t to_ns) { return static_cast<double>(to_ns - from_ns) / 1e6; }

}  // namespace actformer
