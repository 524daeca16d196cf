// Which vehicles are egos and agents, their process names and --egos.

#include <gtest/gtest.h>

#include "sim_harness/launcher/vehicle_roles.h"

namespace actformer::launcher {
namespace {

std::vector<std::string> names(const std::vector<VehicleRole>& roles) {
  std::vector<std::string> out;
  for (const VehicleRole& v : roles) out.push_back(child_name(v));
  return out;
}

TEST(VehicleRoles, OneEgoIsTheClassicRun) {
  const auto roles = vehicle_roles(3, {0}, config::MODE_ACTIVE);
  EXPECT_EQ(names(roles), (std::vector<std::string>{"ego", "agent_1", "agent_2"}));
  EXPECT_EQ(names(vehicle_roles(3, {0}, config::MODE_SINGLE)), (std::vector<std::string>{"ego"}));
}

TEST(VehicleRoles, EveryVehicleAnEgoIsOneProcessEach) {
  const auto roles = vehicle_roles(3, {0, 1, 2}, config::MODE_ACTIVE);
  EXPECT_EQ(names(roles), (std::vector<std::string>{"vehicle_0", "vehicle_1", "vehicle_2"}));
  EXPECT_EQ(node_names(roles[1]), (std::vector<std::string>{"agent_1", "ego_1"}));
  EXPECT_EQ(names(process_roles(roles, true)),
            (std::vector<std::string>{"agent_0", "ego", "agent_1", "ego_1", "agent_2", "ego_2"}));
  EXPECT_EQ(names(vehicle_roles(3, {0, 1, 2}, config::MODE_SINGLE)), (std::vector<std::string>{"ego", "ego_1", "ego_2"}));
}

TEST(VehicleRoles, AVehicleAskedByAnotherEgoServes) {
  // Ego 2 alone: vehicle 0 is asked (it serves), 2 is not.
  EXPECT_EQ(names(vehicle_roles(3, {2}, config::MODE_ACTIVE)), (std::vector<std::string>{"agent_0", "agent_1", "ego_2"}));
  EXPECT_EQ(ego_output_dir("run", 0), "run");
  EXPECT_EQ(ego_output_dir("run", 2), "run/ego_2");
}

TEST(VehicleRoles, EgosAreParsedAndCheckedAgainstTheCars) {
  EXPECT_EQ(*parse_egos("all", 3), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_TRUE(parse_egos("none", 3)->empty());
  EXPECT_EQ(*parse_egos("2,0", 3), (std::vector<uint32_t>{2, 0}));
  for (const char* bad : {"3", "-1", "x", "1,1", "", "1;2"}) {
    const auto parsed = parse_egos(bad, 3);
    EXPECT_FALSE(parsed.is_ok()) << bad;
  }
  EXPECT_NE(parse_egos("1,1", 3).status().message().find("named twice"), std::string::npos);
}

}  // namespace
}  // namespace actformer::launcher
