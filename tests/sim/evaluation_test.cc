// The AP evaluator on hand-made cases.

#include <gtest/gtest.h>

#include "sim_harness/grading/evaluation.h"

namespace actformer::grading {
namespace {

BevBox car(float x, float y, float score = 1, float yaw = 0) {
  BevBox b;
  b.center = {x, y, 0.8f};
  b.size = {4, 2, 1.6f};
  b.yaw = yaw;
  b.score = score;
  return b;
}

double ap(const std::vector<BevBox>& d, const std::vector<BevBox>& g, std::size_t t = 0) {
  ApEvaluator eval;
  std::vector<GroundTruthBox> truth;
  for (const BevBox& b : g) truth.push_back({b, true});
  eval.add_frame(d, truth);
  return eval.average_precision(t, Category::kVehicle, false);
}

TEST(ApEvaluator, PerfectDetectionsGiveOne) {
  const std::vector<BevBox> g = {car(0, 0), car(10, 5, 1, 0.7f)};
  EXPECT_DOUBLE_EQ(ap(g, g, 0), 1.0);
  EXPECT_DOUBLE_EQ(ap(g, g, 1), 1.0);
}

TEST(ApEvaluator, ShiftedBoxHasKnownIou) {
  // 4 x 2 box shifted 1 m along its length: overlap 3 x 2 = 6, union 10, IoU 0.6.
  EXPECT_NEAR(bev_iou(car(0, 0), car(1, 0)), 0.6, 1e-6);
  EXPECT_DOUBLE_EQ(ap({car(1, 0)}, {car(0, 0)}, 0), 1.0);  // TP at 0.5
  EXPECT_DOUBLE_EQ(ap({car(1, 0)}, {car(0, 0)}, 1), 0.0);  // FP at 0.7
  // Rotated by 90 degrees about the same centre: overlap 2 x 2 = 4, union 12.
  EXPECT_NEAR(bev_iou(car(0, 0), car(0, 0, 1, 1.5707963f)), 1.0 / 3.0, 1e-5);
}

BevBox sized(float x, float length, float width) {
  BevBox b = car(x, 0);
  b.size = {length, width, 1.6f};
  return b;
}

TEST(ApEvaluator, AnIouExactlyAtTheThresholdMatches) {
  // Shifted by d along a length L: IoU = (L - d) / (L + d), exact in binary
  // for these integers: 2 / 4 = 0.5 and 14 / 20 = 0.7 (the double nearest
  // 0.7, as the threshold is).
  ASSERT_EQ(bev_iou(sized(0, 3, 2), sized(1, 3, 2)), 0.5);
  ASSERT_EQ(bev_iou(sized(0, 17, 1), sized(3, 17, 1)), 0.7);
  EXPECT_DOUBLE_EQ(ap({sized(1, 3, 2)}, {sized(0, 3, 2)}, 0), 1.0);  // TP at exactly 0.5
  EXPECT_DOUBLE_EQ(ap({sized(3, 17, 1)}, {sized(0, 17, 1)}, 1), 1.0);  // TP at exactly 0.7
  // Just below: a false positive.
  EXPECT_DOUBLE_EQ(ap({sized(1.01f, 3, 2)}, {sized(0, 3, 2)}, 0), 0.0);
}

TEST(ApEvaluator, DuplicatesAreFalsePositives) {
  // One ground truth, two detections on it: precision 1 at recall 1 first,
  // the duplicate adds a false positive after full recall: AP stays 1.
  EXPECT_DOUBLE_EQ(ap({car(0, 0, 0.9f), car(0, 0, 0.8f)}, {car(0, 0)}), 1.0);
  // A duplicate scored above the only true positive costs precision: 1/2 at recall 1.
  ApEvaluator eval;
  eval.add_frame({car(0, 0, 0.9f)}, {{car(0, 0), true}});
  eval.add_frame({car(0, 0, 0.95f), car(0, 0, 0.97f)}, {{car(0, 0), true}});
  // Sorted: 0.97 TP (frame 2), 0.95 FP (dup), 0.9 TP (frame 1): P/R = 1/.5, .5/.5, .667/1 -> AP = .5 + .5 * .667.
  EXPECT_NEAR(eval.average_precision(0, Category::kVehicle, false), 0.5 + 0.5 * 2.0 / 3.0, 1e-9);
}

TEST(ApEvaluator, MissesCapRecall) {
  EXPECT_DOUBLE_EQ(ap({car(0, 0)}, {car(0, 0), car(20, 0)}), 0.5);
  EXPECT_DOUBLE_EQ(ap({}, {car(0, 0)}), 0.0);
}

TEST(ApEvaluator, ScoreOrderingMatters) {
  // FP 0.9, TP 0.8, TP 0.7 over 2 GT: P = 0, 1/2, 2/3 at R = 0, 1/2, 1;
  // envelope 2/3 everywhere -> AP = 2/3. With the FP scored last, AP = 1.
  const std::vector<BevBox> g = {car(0, 0), car(20, 0)};
  EXPECT_NEAR(ap({car(50, 50, 0.9f), car(0, 0, 0.8f), car(20, 0, 0.7f)}, g), 2.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(ap({car(50, 50, 0.1f), car(0, 0, 0.8f), car(20, 0, 0.7f)}, g), 1.0);
}

TEST(ApEvaluator, InvisibleGroundTruthIsDroppedWhenAsked) {
  ApEvaluator eval;
  eval.add_frame({car(0, 0)}, {{car(0, 0), true}, {car(20, 0), false}});
  EXPECT_DOUBLE_EQ(eval.average_precision(0, Category::kVehicle, false), 0.5);
  EXPECT_DOUBLE_EQ(eval.average_precision(0, Category::kVehicle, true), 1.0);
  EXPECT_EQ(eval.ground_truth_count(Category::kVehicle, true), 1u);
}

TEST(ApEvaluator, ClassesMustMatch) {
  BevBox pedestrian = car(0, 0);
  pedestrian.object_class = 2;
  EXPECT_DOUBLE_EQ(ap({pedestrian}, {car(0, 0)}), 0.0);
}

}  // namespace
}  // namespace actformer::grading
