#include <gtest/gtest.h>

#include "common/stage_timer.h"

namespace sigma {
namespace {

TEST(StageTimer, NullTimesRecordsNothing) {
  StageTimer t(nullptr, "detect");
  t.stop();  // no clock, no crash
  StageTimes times;
  EXPECT_TRUE(times.names().empty());
  EXPECT_EQ(times.json(), "");
}

TEST(StageTimer, AccumulatesPerStageInFirstTimedOrder) {
  StageTimes times;
  for (int k = 0; k < 3; ++k) {
    StageTimer a(&times, "match");
    StageTimer b(&times, "detect");
    b.stop();  // stopped early: counted once, not again by the destructor
  }
  times.add("solve", 2.5);
  times.add("solve", 1.5, 2);
  ASSERT_EQ(times.names(), (std::vector<std::string>{"detect", "match", "solve"}));
  EXPECT_EQ(times.calls("detect"), 3);
  EXPECT_EQ(times.calls("match"), 3);
  EXPECT_EQ(times.calls("solve"), 3);
  EXPECT_GE(times.ms("detect"), 0.0);
  EXPECT_DOUBLE_EQ(times.ms("solve"), 4.0);
  EXPECT_EQ(times.ms("missing"), 0.0);
  EXPECT_EQ(times.calls("missing"), 0);
  const std::string j = times.json("_ms", 2.0);
  EXPECT_NE(j.find("\"solve_ms\":2.000"), std::string::npos) << j;
  EXPECT_LT(j.find("detect_ms"), j.find("match_ms")) << j;
  times.clear();
  EXPECT_TRUE(times.names().empty());
}

}  // namespace
}  // namespace sigma
