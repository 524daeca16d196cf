#pragma once
// A recorded dataset behind the sensor seam, whatever its format: its
// scenes, each a run of frames seen by a set of agents (the vehicles with
// cameras), each agent's camera frame (images, intrinsics, mounts, pose) and
// each frame's annotations. Everything a RecordedDataset hands out is in the
// project's conventions (docs/CONVENTIONS.md): a right-handed world with z
// up, the vehicle frame x forward, y left, z up, OpenCV cameras, 4x4 double
// poses, box sizes as length, width, height. The formats' own conventions
// are converted once, when the files are read (docs/DATASETS.md).
//
// Frames are numbered 0.. in scene order (not by the dataset's file index).
// Thread-safe for concurrent reads once opened.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/status.h"
#include "common/vehicle/camera_source.h"
#include "datasets/box_class.h"

namespace actformer::datasets {

// One annotated box of a frame, in the world frame.
struct RecordedBox {
  std::string instance;      // the dataset's instance token or vehicle id
  std::string category;      // the dataset's own class name ("vehicle.car"; OPV2V: "vehicle")
  BoxClass object_class = BoxClass::kOther;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // box centre, world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // length, width, height
  double yaw = 0;                                    // about world z, 0 = along world x
  double speed_mps = 0;                              // when the format records it (OPV2V), else 0
};

struct RecordedScene {
  std::string name;             // "scene_5"; OPV2V: the scenario folder "2021_08_18_19_48_05"
  std::size_t frame_count = 0;
  std::vector<uint32_t> agents; // the vehicles with cameras, ascending (V2X-Sim 1..N; OPV2V cav ids)
  std::vector<uint64_t> file_indices;  // the dataset's own index of each frame (file names, timestamps)
};

class RecordedDataset {
 public:
  virtual ~RecordedDataset() = default;
  virtual const std::vector<RecordedScene>& scenes() const = 0;
  // The camera frame of `agent` at frame `frame` of scene `scene` (indices
  // into scenes() and its frames); the images are read and decoded here.
  // Errors name the file and the field.
  virtual Result<vehicle::CameraFrame> camera_frame(std::size_t scene, std::size_t frame, uint32_t agent) const = 0;
  // The vehicle's pose alone (world_T_vehicle of camera_frame()), without
  // reading its images: for a dataset clock that publishes every pose.
  virtual Result<geometry::Mat4> vehicle_pose(std::size_t scene, std::size_t frame, uint32_t agent) const = 0;
  // Every annotated box of the frame, world frame.
  virtual Result<std::vector<RecordedBox>> annotations(std::size_t scene, std::size_t frame) const = 0;
  // The time between frames the format records at (stamps of camera frames
  // are frame * period).
  virtual uint64_t frame_period_ns() const = 0;

  // The index of the scene named `name`; not_found listing the names otherwise.
  Result<std::size_t> find_scene(const std::string& name) const;
};

}  // namespace actformer::datasets
