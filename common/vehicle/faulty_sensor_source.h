#pragma once
// Application faults, the ones collaborative-perception papers measure, as a
// SensorSource wrapped around the real one (main() wires it in; the node
// does not know):
//   - pose noise: the vehicle believes it stands at a perturbed pose (x, y
//     and yaw, Gaussian or Laplace with the given standard deviations,
//     seeded). It publishes that pose and projects requests with it, while
//     its features were captured at the true pose, as a localization error
//     does;
//   - time delay: frame f is answered with the frame captured k ticks
//     earlier (its features, pose and capture stamp), labelled f;
//   - clock error: capture stamps are shifted by the vehicle clock's error
//     at capture (a skew, and a drift that grows; vehicle_clock.h). The
//     node stamps the clock exchange with the same VehicleClock, so the
//     ego's estimate sees the error the stamps carry.
// Off (all zero) it returns the inner source's frames unchanged.

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <random>

#include "common/vehicle/sensor_source.h"
#include "common/vehicle/vehicle_clock.h"

namespace actformer::vehicle {

struct ApplicationFaults {
  enum class Noise { kGaussian, kLaplace };
  double position_std_m = 0;  // per axis, x and y
  double yaw_std_deg = 0;
  Noise noise = Noise::kGaussian;
  uint64_t seed = 1;
  uint32_t delay_frames = 0;  // at most 10 (each held frame costs a frame of feature maps)
  double clock_skew_ms = 0;
  double clock_drift_ppm = 0;

  ClockFault clock() const { return {clock_skew_ms, clock_drift_ppm}; }
  bool any() const { return position_std_m > 0 || yaw_std_deg > 0 || delay_frames > 0 || clock().any(); }
  // Ok iff the deviations are finite and non-negative, delay_frames <= 10
  // and the clock fault is valid (ClockFault::validate).
  Status validate() const;
};

class FaultySensorSource final : public SensorSource {
 public:
  // `clock`: the vehicle's clock, whose error shifts the capture stamps;
  // null: one of the faults' clock() of its own.
  FaultySensorSource(std::shared_ptr<SensorSource> inner, ApplicationFaults faults, std::shared_ptr<const VehicleClock> clock = nullptr);
  Result<FrameFeatures> capture(const FrameTick& tick) override;
  void keep_images(bool keep) override { inner_->keep_images(keep); }

 private:
  void perturb_pose(FrameFeatures& frame);
  double draw(double std_dev);

  std::shared_ptr<SensorSource> inner_;
  const ApplicationFaults faults_;
  const std::shared_ptr<const VehicleClock> clock_;
  std::mutex mutex_;
  std::mt19937_64 random_;
  std::deque<FrameFeatures> captured_;  // with a delay: the last delay_frames + 1 frames, oldest first
};

}  // namespace actformer::vehicle
