// The launcher's fault schedule text: every action and trigger, the order
// kept, and bad events refused with the event named.

#include <gtest/gtest.h>

#include "sim_harness/launcher/fault_schedule.h"

namespace actformer::launcher {
namespace {

TEST(FaultSchedule, ParsesEveryActionAndTriggerInOrder) {
  auto schedule = parse_fault_schedule(
      " kill agent_2@frame=10; restart agent_2 @ t=8.5;stop world@frame=3; cont world@frame=4; term ego@t=60; "
      "partition agent_12@frame=5; heal agent_12@frame=9;");
  ASSERT_TRUE(schedule.is_ok()) << schedule.status().message();
  ASSERT_EQ(schedule->size(), 7u);
  const ProcessFault& restart = (*schedule)[1];
  EXPECT_EQ(restart.action, ProcessFault::Action::kRestart);
  EXPECT_EQ(restart.target, "agent_2");
  EXPECT_EQ(restart.trigger, ProcessFault::Trigger::kSeconds);
  EXPECT_DOUBLE_EQ(restart.at, 8.5);
  EXPECT_EQ((*schedule)[5].action, ProcessFault::Action::kPartition);
  EXPECT_EQ((*schedule)[5].target, "agent_12");
  EXPECT_EQ((*schedule)[6].action, ProcessFault::Action::kHeal);
  EXPECT_STREQ(action_name((*schedule)[2].action), "stop");
  EXPECT_EQ((*schedule)[0].to_json()["frame"], 10.0);
}

TEST(FaultSchedule, TriggersFireOnceTheirFrameOrTimeHasPassed) {
  const ProcessFault at_frame = (*parse_fault_schedule("kill agent_1@frame=5"))[0];
  EXPECT_FALSE(at_frame.due(4, 100.0));
  EXPECT_TRUE(at_frame.due(5, 0.0));
  const ProcessFault at_time = (*parse_fault_schedule("kill agent_1@t=2"))[0];
  EXPECT_FALSE(at_time.due(1000, 1.99));
  EXPECT_TRUE(at_time.due(0, 2.0));
}

TEST(FaultSchedule, EmptyTextIsNoFaults) {
  auto schedule = parse_fault_schedule("  ;  ");
  ASSERT_TRUE(schedule.is_ok());
  EXPECT_TRUE(schedule->empty());
}

TEST(FaultSchedule, BadEventsAreRefusedWithTheEventNamed) {
  for (const char* text : {"explode agent_1@frame=3", "kill agent_x@frame=3", "kill agent_1", "kill agent_1@frame=2.5",
                           "kill agent_1@tick=3", "kill launcher@t=1", "kill agent_1@frame=-1"}) {
    auto schedule = parse_fault_schedule(text);
    ASSERT_FALSE(schedule.is_ok()) << text;
    EXPECT_NE(schedule.status().message().find(text), std::string::npos) << schedule.status().message();
  }
}

}  // namespace
}  // namespace actformer::launcher
