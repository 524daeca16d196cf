#pragma once
// The semantic features a (simulated) trained backbone emits per feature
// pixel, before they are embedded into C channels. Object attributes are
// premultiplied by the pixel's total objectness, so bilinear blending keeps
// them consistent: attribute = channel / objectness.

namespace actformer::features {

enum SemanticChannel : int {
  kObjCar = 0,
  kObjTruck = 1,
  kObjPedestrian = 2,
  kObjCyclist = 3,
  kSurfaceDepth = 4,  // metres / kDepthScale, of whatever the pixel sees
  kCenterX = 5,       // object centre in the camera frame, / kPositionScale (premultiplied)
  kCenterY = 6,
  kCenterZ = 7,
  kHeadingX = 8,      // object heading (unit x axis) in the camera frame (premultiplied)
  kHeadingY = 9,
  kHeadingZ = 10,
  kLength = 11,       // metres / kSizeScale (premultiplied)
  kWidth = 12,
  kHeight = 13,
  kVisibility = 14,   // visible fraction of the object (premultiplied)
  kBias = 15,         // constant 1
  kSemanticChannels = 16,
};

inline constexpr int kNumClasses = 4;
inline constexpr float kDepthScale = 50.f;
inline constexpr float kPositionScale = 50.f;
inline constexpr float kSizeScale = 10.f;
inline constexpr float kMaxSurfaceDepth = 100.f;  // sky and far surfaces saturate here

}  // namespace actformer::features
