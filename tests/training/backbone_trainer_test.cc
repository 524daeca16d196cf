// The backbone trainer on a tiny simulated set: the samples pair each
// camera image with the teacher's noise-free semantic target; the loss
// falls, also with the targets in the ray frame; the same seed gives the
// same weights bit for bit.

#include <gtest/gtest.h>

#include <cmath>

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

// One object pixel (a car, share 1, centre 10 m ahead) and one empty pixel.
torch::Tensor two_pixel_target() {
  torch::Tensor t = torch::zeros({1, features::kSemanticChannels, 1, 2});
  t[0][features::kObjCar][0][0] = 1;
  t[0][features::kCenterZ][0][0] = 10 / features::kPositionScale;
  for (int x = 0; x < 2; ++x) {
    t[0][features::kSurfaceDepth][0][x] = 8 / features::kDepthScale;
    t[0][features::kBias][0][x] = 1;
  }
  return t;
}

TEST(BackboneLoss, FusionUnitsCountsTheCentreErrorInMetres) {
  const torch::Tensor target = two_pixel_target();
  EXPECT_EQ(backbone_loss(BackboneLoss::kFusionUnits, target, target).item<float>(), 0.f);
  torch::Tensor decoded = target.clone();
  decoded[0][features::kCenterZ][0][0] = 12 / features::kPositionScale;  // 2 m too far
  // Object pixel: huber(2 m, delta 1) = 1.5, plus the premultiplied squared
  // error (2 / 50)^2, times the pixel weight 1 + 4 * 1; mean over 2 pixels.
  const float expected = (1 + kObjectPixelWeight) * (1.5f + kPremultipliedWeight * 0.0016f) / 2;
  EXPECT_NEAR(backbone_loss(BackboneLoss::kFusionUnits, decoded, target).item<float>(), expected, 1e-5);
  // Halving the decoded objectness doubles the centre the fusion reads (20 m,
  // 10 m off) unless the premultiplied centre halves with it. The
  // fusion-units loss prefers the consistent pair by the Huber of 10 m; the
  // squared loss prefers the inconsistent one.
  torch::Tensor halved = target.clone();
  halved[0][features::kObjCar][0][0] = 0.5;
  torch::Tensor consistent = halved.clone();
  consistent[0][features::kCenterZ][0][0] = 5 / features::kPositionScale;
  const auto fusion_units = [&](const torch::Tensor& d) { return backbone_loss(BackboneLoss::kFusionUnits, d, target).item<float>(); };
  const auto squared = [&](const torch::Tensor& d) { return backbone_loss(BackboneLoss::kSquared, d, target).item<float>(); };
  EXPECT_GT(fusion_units(halved), fusion_units(consistent) + (1 + kObjectPixelWeight) * 9.5f / 2 - 0.5f);
  EXPECT_LT(squared(halved), squared(consistent));
}

TEST(BackboneLoss, FusionUnitsCountsDepthRelatively) {
  const torch::Tensor target = two_pixel_target();
  torch::Tensor decoded = target.clone();
  decoded[0][features::kSurfaceDepth][0][1] = 10 / features::kDepthScale;  // the empty pixel: 2 m of 8 m too far
  const float expected = (kDepthWeight * 0.25f + kPremultipliedWeight * 0.04f * 0.04f) / 2;  // relative 0.25, premultiplied (2 / 50)^2
  EXPECT_NEAR(backbone_loss(BackboneLoss::kFusionUnits, decoded, target).item<float>(), expected, 1e-5);
}

TEST(BackboneLoss, CentreErrorIsTheGroundPlaneDistanceOnObjectPixels) {
  const torch::Tensor target = two_pixel_target();
  torch::Tensor decoded = target.clone();
  decoded[0][features::kCenterX][0][0] = 3 / features::kPositionScale;
  decoded[0][features::kCenterZ][0][0] = 14 / features::kPositionScale;
  decoded[0][features::kCenterY][0][0] = 5 / features::kPositionScale;  // height: not on the ground plane
  const CentreError e = centre_error(decoded, target);
  EXPECT_EQ(e.pixels, 1);
  EXPECT_NEAR(e.metres_sum, 5.0, 1e-4);  // (3, 4) m
}

TEST(BackboneLoss, CentreErrorInTheRayFrameIsMeasuredInTheCameraFrame) {
  // The car, 2 m to the right at 10 m, is on the object pixel's ray (u = 0.2):
  // in the ray frame its centre is 0 beside the ray (two_pixel_target's X).
  const torch::Tensor target = two_pixel_target();
  torch::Tensor rays = torch::zeros({1, 2, 1, 2});
  rays[0][0][0][0] = 0.2f;
  torch::Tensor decoded = target.clone();
  decoded[0][features::kCenterZ][0][0] = 12 / features::kPositionScale;  // 2 m too far along the ray: 0.4 m to the side too
  const CentreError e = centre_error(decoded, target, rays);
  EXPECT_EQ(e.pixels, 1);
  EXPECT_NEAR(e.metres_sum, std::hypot(0.4, 2.0), 1e-4);
  EXPECT_NEAR(centre_error(decoded, target).metres_sum, 2.0, 1e-4) << "read as the camera frame, the sideways error is missed";
}

TEST(BackboneTrainer, TheRayFrameLossFallsAndItsModelNamesTheFrame) {
  auto train = make_backbone_samples(tiny_spec(101));
  ASSERT_TRUE(train.is_ok());
  BackboneTrainOptions options;
  options.net = {.channels = 16, .width = 16, .rays = true};
  options.epochs = 10;
  options.batch = 4;
  options.learning_rate = 3e-3;
  options.loss = BackboneLoss::kFusionUnits;
  options.object_frame = config::OBJECT_FRAME_RAY;
  TrainedBackbone trained = train_backbone(*train, *train, options);
  EXPECT_LT(trained.curve.back().train_loss, 0.7 * trained.curve.front().train_loss);
  EXPECT_LT(trained.curve.back().heldout.centre_error_m, trained.curve.front().heldout.centre_error_m);
  const BackboneQuality camera = evaluate_backbone(trained.net, trained.decoder, *train, options.loss, config::OBJECT_FRAME_CAMERA);
  EXPECT_NE(camera.loss, trained.curve.back().heldout.loss) << "the targets were not brought to the ray frame";
}

TEST(BackboneTrainer, TheFusionUnitsLossFallsToo) {
  auto train = make_backbone_samples(tiny_spec(101));
  ASSERT_TRUE(train.is_ok());
  BackboneTrainOptions options;
  options.net = {.channels = 16, .width = 16, .rays = true, .ground_depth = true};
  options.epochs = 10;
  options.batch = 4;
  options.learning_rate = 3e-3;
  options.loss = BackboneLoss::kFusionUnits;
  const TrainedBackbone trained = train_backbone(*train, {}, options);
  EXPECT_LT(trained.curve.back().train_loss, 0.7 * trained.curve.front().train_loss);
}

}  // namespace
}  // namespace actformer::training
