// Application faults against what they must do to a frame, computed here
// from the inner source's frames: delay returns the frame k ticks old under
// the new id, skew and drift shift stamps (by the shared clock's error), pose noise has the asked deviation and
// shape (Gaussian or Laplace) and leaves the features alone.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/vehicle/faulty_sensor_source.h"

namespace actformer::vehicle {
namespace {

// Frame f: the vehicle at (10 f, 0), facing +x, stamp 1000 f, one marker value f.
class CountingSource final : public SensorSource {
 public:
  Result<FrameFeatures> capture(const FrameTick& tick) override {
    FrameFeatures frame;
    frame.frame_id = tick.frame_id;
    frame.capture_stamp_ns = tick.stamp_ns;
    frame.world_T_vehicle(0, 3) = 10.0 * static_cast<double>(tick.frame_id);
    CameraFeatures cam;
    cam.camera_id = static_cast<uint32_t>(tick.frame_id);  // a marker of which capture this is
    frame.cameras.push_back(cam);
    return frame;
  }
};

FrameTick tick(uint64_t f) { return {f, 1000 * f, false}; }

TEST(FaultySensorSource, WithoutFaultsFramesPassUnchanged) {
  FaultySensorSource source(std::make_shared<CountingSource>(), {});
  for (uint64_t f = 0; f < 5; ++f) {
    auto frame = source.capture(tick(f));
    ASSERT_TRUE(frame.is_ok());
    EXPECT_EQ(frame->frame_id, f);
    EXPECT_EQ(frame->cameras[0].camera_id, f);
    EXPECT_EQ(frame->world_T_vehicle, (CountingSource().capture(tick(f))->world_T_vehicle));
  }
}

TEST(FaultySensorSource, DelayAnswersWithTheFrameKTicksOldUnderTheNewId) {
  ApplicationFaults faults;
  faults.delay_frames = 2;
  FaultySensorSource source(std::make_shared<CountingSource>(), faults);
  for (uint64_t f = 0; f < 8; ++f) {
    auto frame = source.capture(tick(f));
    ASSERT_TRUE(frame.is_ok());
    const uint64_t old = f >= 2 ? f - 2 : 0;  // before k frames exist, the oldest held
    EXPECT_EQ(frame->frame_id, f);
    EXPECT_EQ(frame->cameras[0].camera_id, old) << f;
    EXPECT_DOUBLE_EQ(frame->world_T_vehicle(0, 3), 10.0 * static_cast<double>(old));
    EXPECT_EQ(frame->capture_stamp_ns, 1000 * old);  // the stamp tells the truth about the capture
  }
  // The frames go back (a world restart): nothing from before is served.
  auto restarted = source.capture(tick(1));
  ASSERT_TRUE(restarted.is_ok());
  EXPECT_EQ(restarted->cameras[0].camera_id, 1u);
}

TEST(FaultySensorSource, ClockSkewShiftsStampsOnly) {
  ApplicationFaults faults;
  faults.clock_skew_ms = -2.5;
  FaultySensorSource source(std::make_shared<CountingSource>(), faults);
  auto frame = source.capture(tick(7));
  ASSERT_TRUE(frame.is_ok());
  EXPECT_EQ(static_cast<int64_t>(frame->capture_stamp_ns), 7000 - 2'500'000);
  EXPECT_EQ(frame->cameras[0].camera_id, 7u);
}

// The clock's error grows with drift on its base clock, and a source sharing
// that clock shifts each capture by the error at capture time.
TEST(FaultySensorSource, ClockDriftShiftsStampsByTheSharedClocksError) {
  int64_t base = 5'000'000'000;
  ApplicationFaults faults;
  faults.clock_skew_ms = 40;
  faults.clock_drift_ppm = 100;
  auto clock = std::make_shared<const VehicleClock>(faults.clock(), [&base] { return base; });
  FaultySensorSource source(std::make_shared<CountingSource>(), faults, clock);
  EXPECT_EQ(clock->now_ns(), base + 40'000'000);
  auto first = source.capture(tick(1));
  ASSERT_TRUE(first.is_ok());
  EXPECT_EQ(static_cast<int64_t>(first->capture_stamp_ns), 1000 + 40'000'000);
  base += 10'000'000'000;  // 10 s later: 100 ppm of it is 1 ms more
  EXPECT_EQ(clock->now_ns(), base + 41'000'000);
  auto later = source.capture(tick(2));
  ASSERT_TRUE(later.is_ok());
  EXPECT_EQ(static_cast<int64_t>(later->capture_stamp_ns), 2000 + 41'000'000);
}

TEST(VehicleClock, WithoutAFaultIsItsBaseClock) {
  int64_t base = 123;
  const VehicleClock clock({}, [&base] { return base; });
  base = 456'000'000'000;
  EXPECT_EQ(clock.now_ns(), base);
  EXPECT_EQ(clock.error_now_ns(), 0);
}

struct Moments {
  double mean = 0, std = 0, excess_kurtosis = 0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x / static_cast<double>(v.size());
  double m2 = 0, m4 = 0;
  for (double x : v) {
    m2 += std::pow(x - m.mean, 2) / static_cast<double>(v.size());
    m4 += std::pow(x - m.mean, 4) / static_cast<double>(v.size());
  }
  m.std = std::sqrt(m2);
  m.excess_kurtosis = m4 / (m2 * m2) - 3;
  return m;
}

void expect_noise(ApplicationFaults::Noise kind, double kurtosis_low, double kurtosis_high) {
  ApplicationFaults faults;
  faults.position_std_m = 0.4;
  faults.yaw_std_deg = 0.6;
  faults.noise = kind;
  faults.seed = 5;
  FaultySensorSource source(std::make_shared<CountingSource>(), faults);
  std::vector<double> dx, dy, yaw_deg;
  for (uint64_t f = 0; f < 40000; ++f) {
    auto frame = source.capture(tick(f));
    ASSERT_TRUE(frame.is_ok());
    dx.push_back(frame->world_T_vehicle(0, 3) - 10.0 * static_cast<double>(f));
    dy.push_back(frame->world_T_vehicle(1, 3));
    yaw_deg.push_back(std::atan2(frame->world_T_vehicle(1, 0), frame->world_T_vehicle(0, 0)) * 180 / M_PI);
    EXPECT_NEAR(frame->world_T_vehicle(2, 2), 1.0, 1e-9);  // the turn stays in the ground plane
    EXPECT_EQ(frame->cameras[0].camera_id, f);             // features untouched
  }
  for (const auto& [values, std_dev] : {std::pair{dx, 0.4}, std::pair{dy, 0.4}, std::pair{yaw_deg, 0.6}}) {
    const Moments m = moments(values);
    EXPECT_NEAR(m.mean, 0, 0.03 * std_dev);
    EXPECT_NEAR(m.std, std_dev, 0.03 * std_dev);
    EXPECT_GT(m.excess_kurtosis, kurtosis_low);
    EXPECT_LT(m.excess_kurtosis, kurtosis_high);
  }
}

TEST(FaultySensorSource, GaussianPoseNoiseHasTheAskedDeviation) { expect_noise(ApplicationFaults::Noise::kGaussian, -0.3, 0.3); }
TEST(FaultySensorSource, LaplacePoseNoiseHasTheAskedDeviationAndHeavyTails) {
  expect_noise(ApplicationFaults::Noise::kLaplace, 2.0, 4.5);  // Laplace: excess kurtosis 3
}

TEST(FaultySensorSource, OutOfRangeFaultsAreRefused) {
  ApplicationFaults faults;
  faults.delay_frames = 11;
  EXPECT_FALSE(faults.validate().is_ok());
  faults.delay_frames = 0;
  faults.position_std_m = -1;
  EXPECT_FALSE(faults.validate().is_ok());
  faults.position_std_m = std::nan("");
  EXPECT_FALSE(faults.validate().is_ok());
  faults.position_std_m = 0;
  faults.clock_drift_ppm = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(faults.validate().is_ok());
  faults.clock_drift_ppm = 0;
  faults.clock_skew_ms = std::nan("");
  EXPECT_FALSE(faults.validate().is_ok());
  faults.clock_skew_ms = 2000;
  EXPECT_TRUE(faults.validate().is_ok());
}

}  // namespace
}  // namespace actformer::vehicle
