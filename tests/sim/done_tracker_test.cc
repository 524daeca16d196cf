// DoneTracker: a lockstep frame waits for every ego, names the late ones,
// and stops waiting for an ego that left the run.

#include <gtest/gtest.h>

#include "sim_harness/world_server/done_tracker.h"

namespace actformer::sim {
namespace {

TEST(DoneTracker, AFrameEndsWhenEveryEgoIsDone) {
  DoneTracker done(7, {0, 2});
  done.report(0, 3, 7);
  EXPECT_EQ(done.wait(3, 0.05, nullptr), (std::vector<uint32_t>{2}));
  done.report(2, 3, 7);
  EXPECT_TRUE(done.wait(3, 0.05, nullptr).empty());
  EXPECT_EQ(done.wait(4, 0.05, nullptr), (std::vector<uint32_t>{0, 2}));
}

TEST(DoneTracker, OtherRunsAndUnknownEgosChangeNothing) {
  DoneTracker done(7, {0});
  done.report(0, 5, 6);  // an earlier run
  done.report(1, 5, 7);  // an ego nobody told the world about
  EXPECT_EQ(done.wait(5, 0.05, nullptr), (std::vector<uint32_t>{0}));
  EXPECT_EQ(done.stale(), 1u);
  EXPECT_EQ(done.unexpected(), 1u);
}

TEST(DoneTracker, AnEgoThatLeftIsNotWaitedForUntilItReportsAgain) {
  DoneTracker done(7, {0, 1});
  std::vector<std::string> present = {"ego_0", "ego_1"};
  done.watch_presence([&present] { return present; });
  done.report(0, 2, 7);
  done.report(1, 2, 7);
  present = {"ego_0"};  // ego_1 was killed
  done.report(0, 3, 7);
  EXPECT_TRUE(done.wait(3, 1.0, nullptr).empty());
  EXPECT_EQ(done.gone(), (std::vector<uint32_t>{1}));
  done.report(1, 3, 7);  // it came back
  EXPECT_TRUE(done.gone().empty());
  EXPECT_EQ(done.wait(4, 0.1, nullptr), (std::vector<uint32_t>{0}));  // still absent: noticed as gone again
}

TEST(DoneTracker, AnEgoThatNeverReportedIsWaitedForEvenIfAbsent) {
  DoneTracker done(7, {0, 1});
  done.watch_presence([] { return std::vector<std::string>{"ego_0"}; });
  done.report(0, 0, 7);
  EXPECT_EQ(done.wait(0, 0.1, nullptr), (std::vector<uint32_t>{1}));  // frame 0: ego_1 may still be joining
}

TEST(DoneTracker, EgoNamesAreReadFromNodeNames) {
  EXPECT_EQ(egos_named_in({"ego_0", "agent_1", "ego_12", "ego_", "ego_x", "watcher"}), (std::vector<uint32_t>{0, 12}));
}

TEST(DoneTracker, TheWorldsDefaultsFollowEachOther) {
  std::vector<uint32_t> egos;
  std::vector<std::string> wait_for = {"ego_2", "agent_1"};
  resolve_waits(egos, wait_for, true);
  EXPECT_EQ(egos, (std::vector<uint32_t>{2}));
  egos.clear();
  wait_for.clear();
  resolve_waits(egos, wait_for, true);
  EXPECT_EQ(egos, (std::vector<uint32_t>{0}));
  EXPECT_EQ(wait_for, (std::vector<std::string>{"ego_0"}));
}

}  // namespace
}  // namespace actformer::sim
