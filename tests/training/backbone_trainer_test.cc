// The backbone trainer on a tiny simulated set: the samples pair each
// camera image with the teacher's noise-free semantic target; the loss
// falls; the same seed gives the same weights bit for bit.

#include <gtest/gtest.h>

#include "common/features/semantic_layout.h"
#include "training/backbone_trainer.h"

namespace actformer::training {
namespace {

FrameSpec tiny_spec(uint64_t seed) {
  FrameSpec spec;
  spec.seeds = {seed};
  spec.frames = 1;
  spec.frame_step = 1;
  spec.egos_per_frame = 2;
  spec.image_width = 160;
  return spec;
}

TEST(BackboneSamples, EveryCameraOfEveryVehicleWithItsTeachersTarget) {
  auto samples = make_backbone_samples(tiny_spec(101));
  ASSERT_TRUE(samples.is_ok()) << samples.status().message();
  ASSERT_EQ(samples->size(), 12u) << "two vehicles of six cameras";
  bool any_object = false;
  for (const BackboneSample& s : *samples) {
    EXPECT_EQ(s.bgr.cols, 160);
    EXPECT_EQ(s.bgr.rows, 90);
    EXPECT_EQ(s.camera.width, 160);
    EXPECT_EQ(s.width, 20);
    EXPECT_EQ(s.height, 12);
    ASSERT_EQ(s.target.size(), static_cast<std::size_t>(features::kSemanticChannels * 20 * 12));
    const std::size_t plane = 20 * 12;
    for (std::size_t p = 0; p < plane; ++p) {
      EXPECT_EQ(s.target[features::kBias * plane + p], 1.f);
      any_object |= s.target[features::kObjCar * plane + p] > 0.5f;
    }
  }
  EXPECT_TRUE(any_object) << "some camera sees a car";
}

TEST(BackboneTrainer, LossFallsOnATinySetAndTheSameSeedGivesTheSameWeights) {
  auto train = make_backbone_samples(tiny_spec(101));
  auto heldout = make_backbone_samples(tiny_spec(1));
  ASSERT_TRUE(train.is_ok() && heldout.is_ok());
  BackboneTrainOptions options;
  options.net = {.channels = 16, .width = 16};
  options.epochs = 15;
  options.batch = 4;
  options.learning_rate = 3e-3;
  const TrainedBackbone trained = train_backbone(*train, *heldout, options);
  ASSERT_EQ(trained.curve.size(), 16u);
  EXPECT_LT(trained.curve.back().train_loss, 0.7 * trained.curve.front().train_loss);
  EXPECT_EQ(trained.decoder.rows(), features::kSemanticChannels);
  EXPECT_EQ(trained.decoder.cols(), 16);

  options.epochs = 1;
  const TrainedBackbone a = train_backbone(*train, *heldout, options), b = train_backbone(*train, *heldout, options);
  EXPECT_TRUE(a.decoder == b.decoder);
  EXPECT_NE(a.decoder, trained.decoder);
}

}  // namespace
}  // namespace actformer::training
