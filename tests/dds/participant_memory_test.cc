// What a DDS participant costs before it sends anything, over real Fast
// DDS: a vehicle process holds two, and N vehicles on one host hold 2N.
// Fast DDS by default preallocates, and zeroes, one send buffer of the
// largest message size (16 MiB on shared memory) per thread that might
// send; participant_qos (common/pubsub/dds/dds_profiles.h) starts with a few.

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "common/pubsub/dds/dds_bus.h"

namespace actformer::pubsub {
namespace {

// Resident bytes of this process (/proc/self/statm), shared pages included.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

TEST(ParticipantMemory, AParticipantTouchesItsSegmentAndFewSendBuffers) {
  TransportConfig config;
  config.domain_id = 47;
  const double before = resident_bytes();
  auto bus = DdsBus::create("agent_3", config);
  ASSERT_TRUE(bus.is_ok()) << bus.status().to_string();
  const double grown = resident_bytes() - before;
  // The shared-memory segment (zeroed by Fast DDS), four max-size send
  // buffers and 32 MiB for everything else (130 MiB measured with two
  // buffers); with the default pool of ten buffers it grew by 226 MiB.
  const double bound = config.shm_segment_bytes + 4.0 * config.shm_max_message_bytes + (32 << 20);
  EXPECT_LT(grown, bound) << "resident grew by " << grown / (1 << 20) << " MiB";
}

}  // namespace
}  // namespace actformer::pubsub
