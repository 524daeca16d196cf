#include "common/vehicle/vehicle_clock.h"

#include <chrono>
#include <cmath>

namespace actformer::vehicle {

Status ClockFault::validate() const {
  if (!std::isfinite(skew_ms) || std::abs(skew_ms) > 86'400'000.0) return Status::invalid_argument("clock skew must be finite and within a day");
  if (!std::isfinite(drift_ppm) || std::abs(drift_ppm) > 1e4) return Status::invalid_argument("clock drift must be finite and within 1e4 ppm");
  return Status::ok();
}

int64_t system_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

VehicleClock::VehicleClock(ClockFault fault, std::function<int64_t()> base)
    : fault_(fault), base_(base ? std::move(base) : std::function<int64_t()>(system_clock_ns)), start_ns_(base_()) {}

int64_t VehicleClock::error_ns(int64_t base_ns) const {
  if (!fault_.any()) return 0;
  const double elapsed_ns = static_cast<double>(base_ns - start_ns_);
  return static_cast<int64_t>(std::llround(fault_.skew_ms * 1e6 + fault_.drift_ppm * 1e-6 * elapsed_ns));
}

int64_t VehicleClock::now_ns() const {
  const int64_t base = base_();
  return base + error_ns(base);
}

}  // namespace actformer::vehicle
