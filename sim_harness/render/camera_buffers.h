#pragma once
// What the renderer produces for one camera: a shaded BGR image, the depth
// along the optical axis (camera z, metres; +inf where nothing was hit) and
// the instance id of every pixel (kNoInstance, actor id + 1, or
// kBuildingInstanceBase + building index).

#include <cstdint>

#include <opencv2/core.hpp>

namespace actformer::sim {

inline constexpr int32_t kNoInstance = 0;
inline constexpr int32_t kBuildingInstanceBase = 1 << 30;

inline int32_t actor_instance(uint32_t actor_id) { return static_cast<int32_t>(actor_id) + 1; }

struct CameraBuffers {
  cv::Mat rgb;       // CV_8UC3, BGR
  cv::Mat depth;     // CV_32F
  cv::Mat instance;  // CV_32S
};

}  // namespace actformer::sim
