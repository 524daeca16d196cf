// The shipped network serves through the model it is given: one derived
// from the shipped model (another projection, another name) is taken; one
// that describes another network is refused, naming the field that differs.

#include <gtest/gtest.h>

#include "common/vehicle/shipped_network.h"

namespace actformer::vehicle {
namespace {

config::FeatureModel shipped_config() {
  auto shipped = shipped_feature_model();
  EXPECT_TRUE(shipped.is_ok()) << shipped.status().message();
  return shipped.is_ok() ? shipped->config : config::FeatureModel();
}

Status network_for_config(config::FeatureModel config) {
  auto model = features::make_feature_model(std::move(config), "test");
  if (!model.is_ok()) return model.status();
  auto net = shipped_network(*model);
  return net.is_ok() ? Status::ok() : net.status();
}

TEST(ShippedNetwork, AModelDerivedFromTheShippedOneIsTaken) {
  config::FeatureModel derived = shipped_config();
  derived.set_name("shipped_renamed");
  derived.clear_projection();
  derived.clear_projection_decoder();
  derived.clear_projection_rank();
  const Status s = network_for_config(derived);
  EXPECT_TRUE(s.is_ok()) << s.message();
}

TEST(ShippedNetwork, AModelOfAnotherNetworkIsRefusedByField) {
  config::FeatureModel no_rays = shipped_config();
  no_rays.set_network_input_rays(!no_rays.network_input_rays());
  Status s = network_for_config(no_rays);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("does not describe the shipped network: network_input_rays"), std::string::npos) << s.message();

  config::FeatureModel wider_input = shipped_config();
  wider_input.set_network_input_width(wider_input.network_input_width() + 8);
  s = network_for_config(wider_input);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("network_input_width"), std::string::npos) << s.message();

  config::FeatureModel camera_frame = shipped_config();
  camera_frame.set_object_frame(config::OBJECT_FRAME_CAMERA);
  s = network_for_config(camera_frame);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("object_frame"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace actformer::vehicle
