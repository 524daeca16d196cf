#pragma once
// Training frames small enough for a unit test, from the real simulator:
// the intersection at a training seed (101), 3 cars, 320-pixel cameras,
// every second world frame, the first `egos` vehicles as the ego.

#include "training/training_frames.h"

namespace actformer::testing {

inline training::FrameSpec tiny_frame_spec(int world_frames, int egos) {
  training::FrameSpec spec;
  spec.seeds = {101};
  spec.cars = 3;
  spec.frames = world_frames;
  spec.frame_step = 2;
  spec.egos_per_frame = egos;
  spec.image_width = 320;
  return spec;
}

}  // namespace actformer::testing
