#include "common/vehicle/faulty_sensor_source.h"

#include <cmath>

#include <Eigen/Geometry>

namespace actformer::vehicle {

Status ApplicationFaults::validate() const {
  for (double v : {position_std_m, yaw_std_deg}) {
    if (!std::isfinite(v) || v < 0) return Status::invalid_argument("pose noise deviations must be finite and >= 0");
  }
  if (delay_frames > 10) return Status::invalid_argument("answer delay must be at most 10 frames");
  return clock().validate();
}

FaultySensorSource::FaultySensorSource(std::shared_ptr<SensorSource> inner, ApplicationFaults faults, std::shared_ptr<const VehicleClock> clock)
    : inner_(std::move(inner)),
      faults_(faults),
      clock_(clock ? std::move(clock) : std::make_shared<const VehicleClock>(faults.clock())),
      random_(faults.seed) {}

double FaultySensorSource::draw(double std_dev) {
  if (std_dev <= 0) return 0;
  if (faults_.noise == ApplicationFaults::Noise::kGaussian) return std::normal_distribution<double>(0, std_dev)(random_);
  // Laplace with scale b has std b * sqrt(2): the difference of two exponentials.
  const double b = std_dev / std::sqrt(2.0);
  std::exponential_distribution<double> exponential(1.0 / b);
  return exponential(random_) - exponential(random_);
}

void FaultySensorSource::perturb_pose(FrameFeatures& frame) {
  const double dx = draw(faults_.position_std_m), dy = draw(faults_.position_std_m);
  const double dyaw = draw(faults_.yaw_std_deg) * M_PI / 180.0;
  // The error in the vehicle's own frame: a turn about its vertical axis and
  // a shift (isotropic, so its distribution is the same in world axes).
  Eigen::Matrix4d error = Eigen::Matrix4d::Identity();
  error.block<3, 3>(0, 0) = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error(0, 3) = dx;
  error(1, 3) = dy;
  frame.world_T_vehicle = frame.world_T_vehicle * error;
}

Result<FrameFeatures> FaultySensorSource::capture(const FrameTick& tick) {
  auto captured = inner_->capture(tick);
  if (!captured.is_ok() || !faults_.any()) return captured;
  std::lock_guard lock(mutex_);
  FrameFeatures frame = std::move(captured).value();
  if (faults_.delay_frames > 0) {
    if (!captured_.empty() && tick.frame_id < captured_.back().frame_id) captured_.clear();  // the frames went back
    captured_.push_back(std::move(frame));
    while (captured_.size() > faults_.delay_frames + 1) captured_.pop_front();
    frame = captured_.front();  // k ticks old once k + 1 are held
  }
  frame.frame_id = tick.frame_id;
  if (const int64_t error = clock_->error_now_ns(); error != 0) {
    frame.capture_stamp_ns = static_cast<uint64_t>(static_cast<int64_t>(frame.capture_stamp_ns) + error);
  }
  if (faults_.position_std_m > 0 || faults_.yaw_std_deg > 0) perturb_pose(frame);
  return frame;
}

}  // namespace actformer::vehicle
