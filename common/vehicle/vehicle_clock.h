#pragma once
// A vehicle's clock: what it stamps captures and the clock exchange with
// (docs/WIRE.md, "Clocks"). It reads the system clock (ns since the Unix
// epoch) and, as an application fault, adds an error: a fixed skew plus a
// drift that grows from the clock's construction,
//   error(t) = skew_ms + drift_ppm x 1e-6 x (t - start),
// so one clock shared by the sensor source (capture stamps) and the node
// (exchange stamps) is wrong by the same amount in both, as a real
// vehicle's clock is. Without a fault (both zero) it is the system clock.
// Thread-safe (const after construction).

#include <cstdint>
#include <functional>

#include "common/core/status.h"

namespace actformer::vehicle {

struct ClockFault {
  double skew_ms = 0;    // the clock runs this much ahead (negative: behind)
  double drift_ppm = 0;  // and gains this much per million (negative: loses)

  bool any() const { return skew_ms != 0 || drift_ppm != 0; }
  // Ok iff both are finite, |skew| <= 1 day and |drift| <= 1e4 ppm.
  Status validate() const;
};

// The system clock, ns since the Unix epoch.
int64_t system_clock_ns();

class VehicleClock {
 public:
  explicit VehicleClock(ClockFault fault = {}, std::function<int64_t()> base = system_clock_ns);

  // The base clock's time plus the error at it.
  int64_t now_ns() const;
  // The error (ns) at base time `base_ns`.
  int64_t error_ns(int64_t base_ns) const;
  // The error now.
  int64_t error_now_ns() const { return error_ns(base_()); }
  const ClockFault& fault() const { return fault_; }

 private:
  ClockFault fault_;
  std::function<int64_t()> base_;
  int64_t start_ns_;
};

}  // namespace actformer::vehicle
