// The OPV2V reader's parsing on arbitrary text: one cav's frame file
// (%06d.yaml) parsed and checked, then converted to the project's
// conventions (poses, mounts, boxes) as the reader does. An accepted file
// must have a camera and only finite numbers, and its boxes positive sizes.

#include <cmath>
#include <cstdlib>

#include "datasets/opv2v_dataset.h"
#include "datasets/opv2v_frame.h"

using namespace actformer;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto frame = datasets::parse_opv2v_frame(text, "fuzz/000068.yaml");
  if (!frame.is_ok()) return 0;
  if (frame->cameras.empty()) std::abort();
  const geometry::Mat4 world_T_vehicle = datasets::carla_x_to_world(frame->true_ego_pos);
  const geometry::Mat4 vehicle_T_lidar = geometry::inverse_rigid(world_T_vehicle) * datasets::carla_x_to_world(frame->lidar_pose);
  for (const datasets::Opv2vCamera& camera : frame->cameras) {
    const geometry::Mat4 mount = datasets::project_mount_of_carla(vehicle_T_lidar * geometry::inverse_rigid(camera.extrinsic));
    if (!mount.allFinite()) std::abort();
  }
  for (const datasets::RecordedBox& box : datasets::Opv2vDataset::boxes_of({&*frame})) {
    if (!(box.size.array() > 0).all() || !std::isfinite(box.yaw)) std::abort();
  }
  return 0;
}
