// McapReader and merge_mcap_files on files McapWriter made, the result read
// back by the test's own reader (mcap_file_check.h, which shares no code
// with recording/mcap): log-time order across inputs, one channel for a
// topic two inputs share, a truncated input read up to its last whole
// chunk, and the specific errors of bad files, which leave the files as
// they were.

#include "recording/mcap/mcap_merge.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "recording/mcap/mcap_reader.h"
#include "tests/recording/mcap_file_check.h"

namespace actformer::recording {
namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "merge_" + info->name() + "_" + name + ".mcap";
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

const Schema kSchema{"test.Blob", "protobuf", "descriptor-set-bytes"};

// A file with `topics`, one message each at every time in `times`, each
// payload "<topic>@<time>".
void write_file(const std::string& path, const std::vector<std::string>& topics, const std::vector<uint64_t>& times,
                std::size_t chunk_size = 1 << 20, const Schema& schema = kSchema) {
  McapWriterOptions options;
  options.chunk_size = chunk_size;
  auto writer = McapWriter::open(path, options);
  ASSERT_TRUE(writer.is_ok()) << writer.status().to_string();
  std::vector<uint16_t> ids;
  for (const std::string& topic : topics) ids.push_back(*(*writer)->add_channel({topic, "protobuf", schema}));
  for (uint64_t t : times) {
    for (std::size_t i = 0; i < topics.size(); ++i) ASSERT_TRUE((*writer)->write(ids[i], t, topics[i] + "@" + std::to_string(t)).is_ok());
  }
  ASSERT_TRUE((*writer)->close().is_ok());
}

std::map<std::string, std::vector<std::string>> payloads_by_topic(const test::DataSection& data) {
  std::map<std::string, std::vector<std::string>> out;
  for (const test::MessageRecord& m : data.messages) out[data.channels.at(m.channel_id).topic].push_back(m.data);
  return out;
}

TEST(McapMerge, InterleavesTheInputsByLogTimeAndSharesATopicTheyHaveInCommon) {
  const std::string ego = temp_path("ego"), agent = temp_path("agent");
  write_file(ego, {"/tf", "/ego_0/stats"}, {100, 200, 300});
  write_file(agent, {"/agent_1/tf", "/agent_1/camera/CAM_FRONT", "/tf"}, {100, 200, 300, 400});
  auto merged = merge_mcap_files({ego, agent}, ego);
  ASSERT_TRUE(merged.is_ok()) << merged.status().to_string();
  EXPECT_EQ(merged->messages, 6u + 12u);
  EXPECT_EQ(merged->channels, 4u);
  EXPECT_TRUE(merged->truncated.empty());
  EXPECT_FALSE(std::filesystem::exists(ego + ".part"));

  const test::WholeFile file = test::check_whole_file(file_bytes(ego));
  ASSERT_EQ(file.data.messages.size(), 18u);
  for (std::size_t i = 1; i < file.data.messages.size(); ++i) {
    EXPECT_LE(file.data.messages[i - 1].log_time, file.data.messages[i].log_time) << "message " << i;
  }
  const auto by_topic = payloads_by_topic(file.data);
  EXPECT_EQ(by_topic.at("/ego_0/stats"), (std::vector<std::string>{"/ego_0/stats@100", "/ego_0/stats@200", "/ego_0/stats@300"}));
  EXPECT_EQ(by_topic.at("/agent_1/camera/CAM_FRONT").size(), 4u);
  // /tf is one channel with both inputs' messages; of equal times, the first input's first.
  EXPECT_EQ(by_topic.at("/tf"), (std::vector<std::string>{"/tf@100", "/tf@100", "/tf@200", "/tf@200", "/tf@300", "/tf@300", "/tf@400"}));
  ASSERT_TRUE(file.statistics.has_value());
  EXPECT_EQ(file.statistics->message_count, 18u);
  EXPECT_EQ(file.statistics->channel_count, 4u);
}

TEST(McapMerge, ATruncatedInputGivesItsWholeChunks) {
  const std::string ego = temp_path("ego"), agent = temp_path("agent"), out = temp_path("out");
  write_file(ego, {"/ego_0/stats"}, {1, 2, 3});
  std::vector<uint64_t> times;
  for (uint64_t t = 1; t <= 40; ++t) times.push_back(t);
  write_file(agent, {"/agent_1/camera/CAM_FRONT"}, times, /*chunk_size=*/200);
  const std::string whole = file_bytes(agent);
  const test::DataSection chunks = test::check_data_section(whole, whole.size());
  ASSERT_GE(chunks.chunks.size(), 4u);
  // Cut in the middle of the fourth chunk: three whole chunks are left.
  const uint64_t cut = chunks.chunks[3].offset + chunks.chunks[3].size / 2;
  std::filesystem::resize_file(agent, cut);
  const std::size_t whole_messages = test::check_data_section(whole.substr(0, cut), cut).messages.size();
  ASSERT_GT(whole_messages, 0u);

  auto merged = merge_mcap_files({ego, agent}, out);
  ASSERT_TRUE(merged.is_ok()) << merged.status().to_string();
  EXPECT_EQ(merged->truncated, std::vector<std::string>{agent});
  EXPECT_EQ(merged->messages, 3u + whole_messages);
  const test::WholeFile file = test::check_whole_file(file_bytes(out));
  EXPECT_EQ(payloads_by_topic(file.data).at("/agent_1/camera/CAM_FRONT").size(), whole_messages);
}

TEST(McapMerge, ABadInputIsAnErrorNamingItAndLeavesEveryFileAsItWas) {
  const std::string ego = temp_path("ego"), agent = temp_path("agent");
  write_file(ego, {"/ego_0/stats"}, {1, 2, 3});
  write_file(agent, {"/agent_1/camera/CAM_FRONT"}, {1, 2, 3});
  std::string bytes = file_bytes(agent);
  const test::DataSection section = test::check_data_section(bytes, bytes.size());
  ASSERT_FALSE(section.chunks.empty());
  bytes[section.chunks[0].offset + section.chunks[0].size - 3] ^= 0x20;  // inside a message's payload
  std::ofstream(agent, std::ios::binary | std::ios::trunc) << bytes;
  const std::string ego_before = file_bytes(ego);

  auto merged = merge_mcap_files({ego, agent}, ego);
  ASSERT_FALSE(merged.is_ok());
  EXPECT_EQ(merged.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(merged.status().message().find(agent), std::string::npos) << merged.status().message();
  EXPECT_NE(merged.status().message().find("a chunk whose CRC-32 does not match"), std::string::npos) << merged.status().message();
  EXPECT_EQ(file_bytes(ego), ego_before);
  EXPECT_FALSE(std::filesystem::exists(ego + ".part"));
}

TEST(McapMerge, RefusesATopicWithTwoSchemas) {
  const std::string a = temp_path("a"), b = temp_path("b"), out = temp_path("out");
  write_file(a, {"/tf"}, {1});
  write_file(b, {"/tf"}, {2}, 1 << 20, Schema{"test.Other", "protobuf", "other-descriptor-set"});
  auto merged = merge_mcap_files({a, b}, out);
  ASSERT_FALSE(merged.is_ok());
  EXPECT_NE(merged.status().message().find("topic /tf"), std::string::npos) << merged.status().message();
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(McapReader, NamesWhatIsWrongWithAFileAtTheBoundary) {
  const std::string text = temp_path("text");
  std::ofstream(text) << "this is no MCAP file at all";
  auto not_mcap = McapReader::open(text);
  ASSERT_FALSE(not_mcap.is_ok());
  EXPECT_NE(not_mcap.status().message().find("no MCAP magic"), std::string::npos) << not_mcap.status().message();
  EXPECT_EQ(McapReader::open(temp_path("absent")).status().code(), ErrorCode::kIo);

  // A record inside a chunk whose length runs past the chunk (CRC 0: unchecked).
  const std::string good = temp_path("good");
  write_file(good, {"/a"}, {1, 2});
  std::string bytes = file_bytes(good);
  const test::DataSection section = test::check_data_section(bytes, bytes.size());
  const uint64_t chunk = section.chunks[0].offset;
  const uint64_t crc_at = chunk + 9 + 8 + 8 + 8;
  for (int i = 0; i < 4; ++i) bytes[crc_at + i] = 0;
  const uint64_t first_record = crc_at + 4 + 4 + 8;  // after the CRC, the empty compression and records_size
  bytes[first_record + 1 + 6] = 0x7f;               // the first inner record's length: huge
  const std::string bad = temp_path("bad");
  std::ofstream(bad, std::ios::binary) << bytes;
  auto reader = McapReader::open(bad);
  ASSERT_TRUE(reader.is_ok()) << reader.status().to_string();
  auto next = (*reader)->next();
  ASSERT_FALSE(next.is_ok());
  EXPECT_NE(next.status().message().find("runs past the chunk's end"), std::string::npos) << next.status().message();
  EXPECT_NE(next.status().message().find("at byte " + std::to_string(first_record)), std::string::npos) << next.status().message();

  // A byte flipped outside every chunk (in the message index after it): the Data End's CRC catches it.
  bytes = file_bytes(good);
  bytes[chunk + section.chunks[0].size + 9 + 2 + 4 + 2] ^= 0x01;  // a log time in the Message Index
  const std::string flipped = temp_path("flipped");
  std::ofstream(flipped, std::ios::binary) << bytes;
  auto whole = McapReader::open(flipped);
  ASSERT_TRUE(whole.is_ok()) << whole.status().to_string();
  Result<std::optional<McapMessage>> last = std::optional<McapMessage>{};
  do {
    last = (*whole)->next();
  } while (last.is_ok() && *last);
  ASSERT_FALSE(last.is_ok());
  EXPECT_NE(last.status().message().find("the data section's CRC-32 does not match its Data End"), std::string::npos) << last.status().message();
}

TEST(McapReader, ReadsEveryMessageWithItsChannelInFileOrder) {
  const std::string path = temp_path("file");
  write_file(path, {"/a", "/b"}, {5, 6, 7}, /*chunk_size=*/64);
  auto reader = McapReader::open(path);
  ASSERT_TRUE(reader.is_ok()) << reader.status().to_string();
  std::vector<std::string> seen;
  for (;;) {
    auto next = (*reader)->next();
    ASSERT_TRUE(next.is_ok()) << next.status().to_string();
    if (!*next) break;
    const McapMessage& m = **next;
    const Channel& channel = (*reader)->channels().at(m.channel_id);
    EXPECT_EQ(channel.schema.name, "test.Blob");
    EXPECT_EQ(m.data, channel.topic + "@" + std::to_string(m.log_time));
    seen.push_back(m.data);
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"/a@5", "/b@5", "/a@6", "/b@6", "/a@7", "/b@7"}));
  EXPECT_FALSE((*reader)->truncated());
  EXPECT_GE((*reader)->counters().chunks, 2u);
}

}  // namespace
}  // namespace actformer::recording
