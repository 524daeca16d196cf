// The stage breakdown from hand-made records: quantiles per stage, the
// transfer time as request -> response minus the agent's queue and
// serving, partner stages only where a response said them, and the table.

#include <gtest/gtest.h>

#include "sim_harness/launcher/stage_breakdown.h"

namespace actformer::launcher {
namespace {

config::FrameRecord record(double total_ms, double serve_ms, bool answered) {
  config::FrameRecord r;
  r.set_mode("active");
  r.set_n_cars(2);
  r.mutable_latency()->set_total_ms(total_ms);
  r.mutable_latency()->set_selection_ms(1.0);
  config::PartnerOutcome* p = r.add_partners();
  p->set_agent_id(1);
  p->set_request_to_response_ms(answered ? serve_ms + 10.0 : -1.0);
  if (answered) {
    p->set_agent_queue_ms(2.0);
    p->set_agent_serve_ms(serve_ms);
    p->set_decode_ms(0.5);
  }
  return r;
}

TEST(StageBreakdown, QuantilesTransferAndAbsentStages) {
  std::vector<config::FrameRecord> records;
  for (int i = 1; i <= 100; ++i) records.push_back(record(i, i / 8.0, i % 10 != 0));  // exact in binary
  const nlohmann::json stages = stage_times(records);
  EXPECT_DOUBLE_EQ(stages["total"]["p50"].get<double>(), 50);
  EXPECT_DOUBLE_EQ(stages["total"]["p99"].get<double>(), 99);
  EXPECT_EQ(stages["total"]["n"].get<int>(), 100);
  EXPECT_EQ(stages["agent_serve"]["n"].get<int>(), 90) << "only answered partner-frames";
  // request -> response = serve + 10, queue 2: transfer is 8 in every answered frame.
  EXPECT_DOUBLE_EQ(stages["transfer"]["p50"].get<double>(), 8);
  EXPECT_DOUBLE_EQ(stages["transfer"]["p99"].get<double>(), 8);
  EXPECT_DOUBLE_EQ(stages["selection"]["mean"].get<double>(), 1);
  EXPECT_FALSE(stages.contains("nonsense"));

  nlohmann::json run = {{"mode", "active"}, {"n_cars", 2}, {"stages_ms", stages}};
  const std::string table = stage_table({run});
  EXPECT_NE(table.find("active/2"), std::string::npos) << table;
  EXPECT_NE(table.find("transfer"), std::string::npos) << table;
  const std::string csv = stage_csv({run});
  EXPECT_NE(csv.find("active,2,transfer,8.0,8.0,8.0"), std::string::npos) << csv;
}

TEST(StageBreakdown, NoRecordsNoStages) { EXPECT_TRUE(stage_times({}).empty()); }

}  // namespace
}  // namespace actformer::launcher
