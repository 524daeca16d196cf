#pragma once
// An OPV2V split (or an export of ours) as a RecordedDataset:
// <root>/<split>/<scenario>/<cav_id>/%06d.yaml (opv2v_frame.h) and
// %06d_camera<i>.png beside it. A scene is a scenario folder, its agents are
// the cav folders with a non-negative integer name (negative ids are V2XSet's
// road-side units and are not read), its frames the yaml files' indices,
// which every cav must have alike. Opening parses every frame file and checks
// that every camera image exists; camera_frame() reads and decodes them.
//
// Conversions (docs/DATASETS.md), once, here: CARLA's left-handed world
// becomes the project's by flipping y; the vehicle pose is true_ego_pos;
// camera i's mount is true_ego_pos^-1 * lidar_pose * extrinsic^-1 with UE4
// camera axes turned into OpenCV ones ((x, y, z) -> (y, -z, x)); the
// intrinsic is used as it is, the image size is the image's. Annotations are
// the union, by vehicle id, of every cav's `vehicles` (a cav does not list
// itself), class car: the centre is location + center, the size twice the
// extent, the yaw that of `angle`.

#include <map>
#include <memory>
#include <string>

#include "datasets/opv2v_frame.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

// OPV2V's frames are 10 Hz (the index steps by 2 at CARLA's 20 Hz).
inline constexpr uint64_t kOpv2vFramePeriodNs = 100'000'000;

class Opv2vDataset final : public RecordedDataset {
 public:
  // `split`: "train", "validate", "test" (any folder under root); `scenario`:
  // only that scenario folder, or every one when empty.
  static Result<std::shared_ptr<const Opv2vDataset>> open(const std::string& root, const std::string& split, const std::string& scenario = "",
                                                          uint64_t frame_period_ns = kOpv2vFramePeriodNs);

  const std::vector<RecordedScene>& scenes() const override { return scenes_; }
  Result<vehicle::CameraFrame> camera_frame(std::size_t scene, std::size_t frame, uint32_t agent) const override;
  Result<geometry::Mat4> vehicle_pose(std::size_t scene, std::size_t frame, uint32_t agent) const override;
  Result<std::vector<RecordedBox>> annotations(std::size_t scene, std::size_t frame) const override;
  uint64_t frame_period_ns() const override { return period_ns_; }

  // The camera frame a parsed file gives (images read from `cav_folder`), for tests and tools.
  Result<const Opv2vCavFrame*> cav_frame_of(std::size_t scene, std::size_t frame, uint32_t agent) const;
  static Result<vehicle::CameraFrame> camera_frame_of(const Opv2vCavFrame& parsed, const std::string& cav_folder, uint64_t file_index);
  // The boxes of several cavs' files, by vehicle id.
  static std::vector<RecordedBox> boxes_of(const std::vector<const Opv2vCavFrame*>& cavs);

 private:
  Opv2vDataset() = default;
  struct Scene {
    std::string folder;
    std::map<uint32_t, std::vector<Opv2vCavFrame>> frames;  // cav -> frame
    std::map<uint32_t, std::string> cav_folders;           // cav -> its folder
  };
  std::vector<Scene> data_;
  std::vector<RecordedScene> scenes_;
  uint64_t period_ns_ = kOpv2vFramePeriodNs;
};

// "000068" for 68: OPV2V's six-digit file index.
std::string opv2v_index_name(uint64_t index);

}  // namespace actformer::datasets
