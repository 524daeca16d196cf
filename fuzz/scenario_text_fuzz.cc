// The scenario text loader on arbitrary text: parse, fill the default rig,
// validate. An accepted scenario must build its rig and grid.

#include <cstdlib>

#include "common/config/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto scenario = actformer::config::parse_scenario(text, "fuzz.pbtxt");
  if (!scenario.is_ok()) return 0;
  if (!actformer::config::bev_grid_of(*scenario).validate().is_ok()) std::abort();
  for (const auto& camera : actformer::config::camera_rig_of(*scenario)) {
    if (!camera.validate().is_ok()) std::abort();
  }
  return 0;
}
