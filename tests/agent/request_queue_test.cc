// RequestQueue: several egos' requests, earliest deadline first, bounded.

#include <gtest/gtest.h>

#include "agent/request_queue.h"

namespace actformer::agent {
namespace {

msg::QueryRequest request(uint32_t ego, uint32_t within_ms) {
  msg::QueryRequest r;
  r.ego_id(ego);
  r.request_id(ego * 100 + within_ms);
  r.answer_within_ms(within_ms);
  return r;
}

TEST(RequestQueue, ServesEarliestDeadlineFirstThenArrival) {
  RequestQueue queue;
  const auto t0 = RequestQueue::Clock::now();
  queue.push(request(1, 300), {}, t0);
  queue.push(request(2, 100), {}, t0);
  queue.push(request(3, 0), {}, t0);  // no deadline: last
  queue.push(request(4, 100), {}, t0);  // ties with ego 2: after it
  queue.push(request(5, 150), {}, t0 - std::chrono::milliseconds(100));  // arrived earlier: deadline t0 + 50
  std::vector<uint32_t> order;
  for (int i = 0; i < 5; ++i) order.push_back(queue.pop()->request.ego_id());
  EXPECT_EQ(order, (std::vector<uint32_t>{5, 2, 4, 1, 3}));
}

TEST(RequestQueue, AFullQueueDropsTheLatestDeadline) {
  RequestQueue queue(2);
  const auto t0 = RequestQueue::Clock::now();
  EXPECT_FALSE(queue.push(request(1, 100), {}, t0));
  EXPECT_FALSE(queue.push(request(2, 300), {}, t0));
  const auto dropped = queue.push(request(3, 200), {}, t0);
  ASSERT_TRUE(dropped);
  EXPECT_EQ(dropped->request.ego_id(), 2u);
  const auto newest = queue.push(request(4, 900), {}, t0);  // the new one is the latest: it goes
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->request.ego_id(), 4u);
  EXPECT_EQ(queue.size(), 2u);
}

TEST(RequestQueue, DeadlineIsArrivalPlusTheEgosWait) {
  const auto t0 = RequestQueue::Clock::now();
  EXPECT_EQ(RequestQueue::deadline_of(request(1, 80), t0), t0 + std::chrono::milliseconds(80));
  EXPECT_EQ(RequestQueue::deadline_of(request(1, 0), t0), RequestQueue::Clock::time_point::max());
}

TEST(RequestQueue, StopReleasesAWaitingServer) {
  RequestQueue queue;
  std::optional<RequestQueue::Item> got = RequestQueue::Item{};
  std::thread server([&] { got = queue.pop(); });
  queue.stop();
  server.join();
  EXPECT_FALSE(got);
}

}  // namespace
}  // namespace actformer::agent
