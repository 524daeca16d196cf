// McapWriter against the MCAP specification, read back by the test's own
// reader (mcap_file_walk.h, mcap_file_check.h): whole-file round trips,
// shared schemas, the errors, and the file a killed writer leaves.

#include "recording/mcap/mcap_writer.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "tests/recording/mcap_file_check.h"

namespace actformer::recording {
namespace {

using test::check_data_section;
using test::check_whole_file;

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "mcap_" + info->name() + "_" + name + ".mcap";
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

Channel proto_channel(const std::string& topic, const std::string& type, const std::string& descriptor_set) {
  return Channel{topic, "protobuf", Schema{type, "protobuf", descriptor_set}};
}

std::unique_ptr<McapWriter> open_writer(const std::string& path, std::size_t chunk_size) {
  McapWriterOptions options;
  options.profile = "test-profile";
  options.chunk_size = chunk_size;
  auto writer = McapWriter::open(path, options);
  EXPECT_TRUE(writer.is_ok()) << writer.status().to_string();
  return writer.is_ok() ? std::move(writer).value() : nullptr;
}

// Writes messages round robin over channels, with log times that rise
// overall but step back now and then across channels, and remembers them
// as the records they must become.
class MessageSource {
 public:
  void write(McapWriter& writer, const std::vector<uint16_t>& channels, int n) {
    for (int i = 0; i < n; ++i) {
      const uint16_t id = channels[written_.size() % channels.size()];
      const uint64_t time = 1'700'000'000'000'000'000ull + 1000ull * written_.size() + rng_() % 3000;
      std::string payload(rng_() % 200, static_cast<char>('a' + written_.size() % 26));
      EXPECT_TRUE(writer.write(id, time, payload).is_ok());
      written_.push_back({id, sequence_[id]++, time, time, payload});
    }
  }
  const std::vector<test::MessageRecord>& written() const { return written_; }

 private:
  std::mt19937 rng_{7};
  std::map<uint16_t, uint32_t> sequence_;
  std::vector<test::MessageRecord> written_;
};

void write_messages(McapWriter& writer, const std::vector<uint16_t>& channels, int n) {
  MessageSource().write(writer, channels, n);
}

// The failures check_whole_file reports for `bytes`, kept from the test's result.
std::vector<std::string> failures_of(const std::string& bytes) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    check_whole_file(bytes);
  }
  std::vector<std::string> messages;
  for (int i = 0; i < results.size(); ++i) messages.emplace_back(results.GetTestPartResult(i).message());
  return messages;
}

bool mentions(const std::vector<std::string>& failures, const std::string& what) {
  return std::any_of(failures.begin(), failures.end(),
                     [&](const std::string& f) { return f.find(what) != std::string::npos; });
}

TEST(McapWriter, RoundTripIsAValidIndexedFile) {
  const std::string path = temp_path("round_trip");
  auto writer = open_writer(path, 4096);
  ASSERT_TRUE(writer);
  const uint16_t a = *writer->add_channel(proto_channel("/ego_0/a", "pkg.A", "fds-A"));
  const uint16_t b = *writer->add_channel(proto_channel("/ego_0/b", "pkg.A", "fds-A"));
  const uint16_t c = *writer->add_channel(proto_channel("/ego_1/c", "pkg.C", "fds-C"));
  const uint16_t j = *writer->add_channel(Channel{"/json", "json", Schema{}});
  MessageSource source;
  source.write(*writer, {a, b, c, j}, 400);
  ASSERT_TRUE(writer->close().is_ok());

  const std::string bytes = file_bytes(path);
  const test::WholeFile file = check_whole_file(bytes);
  EXPECT_EQ(file.data.header.profile, "test-profile");
  EXPECT_EQ(file.data.header.library, "actformer-dds");
  EXPECT_EQ(file.data.messages, source.written());
  EXPECT_GE(file.data.chunks.size(), 5u);
  EXPECT_EQ(file.summary_channels.at(j).schema_id, 0);
  EXPECT_EQ(file.summary_channels.at(a).topic, "/ego_0/a");
  EXPECT_EQ(file.statistics->channel_message_counts.at(c), 100u);
  std::vector<uint8_t> groups;
  for (const auto& offset : file.summary_offsets) groups.push_back(offset.group_opcode);
  EXPECT_EQ(groups, (std::vector<uint8_t>{0x03, 0x04, 0x0B, 0x08}));
  EXPECT_EQ(writer->counters().messages, 400u);
  EXPECT_EQ(writer->counters().chunks, file.data.chunks.size());
  EXPECT_EQ(writer->counters().bytes_written, bytes.size());
}

TEST(McapWriter, EveryChunkCarriesTheSchemaAndChannelItsMessagesNeed) {
  const std::string path = temp_path("self_contained");
  auto writer = open_writer(path, 512);
  ASSERT_TRUE(writer);
  const uint16_t a = *writer->add_channel(proto_channel("/a", "pkg.A", "fds-A"));
  write_messages(*writer, {a}, 50);
  ASSERT_TRUE(writer->close().is_ok());
  const std::string bytes = file_bytes(path);
  const test::WholeFile file = check_whole_file(bytes);
  ASSERT_GE(file.data.chunks.size(), 3u);
  // check_chunk fails on a Message before its Channel inside a chunk; here
  // each chunk must also open with the Schema and the Channel.
  for (const test::Record& record : file.data.chunks) {
    const auto chunk = test::parse_chunk(record.content);
    ASSERT_TRUE(chunk);
    const auto inner = test::walk_records(chunk->records, 0, chunk->records.size()).records;
    ASSERT_GE(inner.size(), 3u);
    EXPECT_EQ(inner[0].opcode, 0x03);
    EXPECT_EQ(inner[1].opcode, 0x04);
  }
}

TEST(McapWriter, ChannelsWithTheSameSchemaShareItsId) {
  const std::string path = temp_path("schemas");
  auto writer = open_writer(path, 1 << 20);
  ASSERT_TRUE(writer);
  const uint16_t a = *writer->add_channel(proto_channel("/a", "pkg.A", "fds-A"));
  const uint16_t b = *writer->add_channel(proto_channel("/b", "pkg.A", "fds-A"));
  const uint16_t other_data = *writer->add_channel(proto_channel("/c", "pkg.A", "fds-A2"));
  const uint16_t other_name = *writer->add_channel(proto_channel("/d", "pkg.D", "fds-A"));
  write_messages(*writer, {a, b, other_data, other_name}, 8);
  ASSERT_TRUE(writer->close().is_ok());
  const test::WholeFile file = check_whole_file(file_bytes(path));
  const auto& channels = file.summary_channels;
  EXPECT_EQ(channels.at(a).schema_id, channels.at(b).schema_id);
  EXPECT_NE(channels.at(a).schema_id, channels.at(other_data).schema_id);
  EXPECT_NE(channels.at(a).schema_id, channels.at(other_name).schema_id);
  EXPECT_EQ(file.summary_schemas.size(), 3u);
  EXPECT_EQ(file.statistics->schema_count, 3u);
}

TEST(McapWriter, RejectsWhatTheContractForbids) {
  auto writer = open_writer(temp_path("errors"), 1 << 20);
  ASSERT_TRUE(writer);
  const auto code = [](const Result<uint16_t>& r) { return r.status().code(); };
  EXPECT_EQ(code(writer->add_channel(proto_channel("", "pkg.A", "x"))), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "", Schema{}})), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "protobuf", Schema{"pkg.A", "jsonschema", "{}"}})),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "protobuf", Schema{}})), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "protobuf", Schema{"pkg.A", "protobuf", ""}})),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "json", Schema{"", "jsonschema", "{}"}})),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(Channel{"/t", "json", Schema{"", "", "{}"}})), ErrorCode::kInvalidArgument);
  const auto id = writer->add_channel(Channel{"/t", "cdr", Schema{"pkg/T", "ros2msg", "int32 x"}});
  ASSERT_TRUE(id.is_ok()) << "any non-empty message encoding is accepted";
  const auto twice = writer->add_channel(proto_channel("/t", "pkg.A", "x"));
  EXPECT_EQ(code(twice), ErrorCode::kInvalidArgument);
  EXPECT_NE(twice.status().message().find("/t"), std::string::npos);
  EXPECT_EQ(writer->write(0, 1, "x").code(), ErrorCode::kNotFound);
  EXPECT_EQ(writer->write(*id + 1, 1, "x").code(), ErrorCode::kNotFound);
  EXPECT_TRUE(writer->write(*id, 1, "x").is_ok());
  ASSERT_TRUE(writer->close().is_ok());
  EXPECT_EQ(writer->write(*id, 2, "x").code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(writer->add_channel(proto_channel("/u", "pkg.A", "x"))), ErrorCode::kInvalidArgument);
  EXPECT_EQ(writer->counters().messages, 1u);
}

TEST(McapWriter, OpenFailsWithAnIoErrorWhereNoFileCanBeMade) {
  const auto writer = McapWriter::open(::testing::TempDir() + "no/such/folder/x.mcap", {});
  ASSERT_FALSE(writer.is_ok());
  EXPECT_EQ(writer.status().code(), ErrorCode::kIo);
}

TEST(McapWriter, CloseIsIdempotentAndAnEmptyRecordingIsValid) {
  const std::string path = temp_path("empty");
  auto writer = open_writer(path, 1 << 20);
  ASSERT_TRUE(writer);
  ASSERT_TRUE(writer->close().is_ok());
  const uint64_t size = writer->counters().bytes_written;
  EXPECT_TRUE(writer->close().is_ok());
  writer.reset();  // the destructor closes again: nothing more is written
  const std::string bytes = file_bytes(path);
  EXPECT_EQ(bytes.size(), size);
  const test::WholeFile file = check_whole_file(bytes);
  EXPECT_TRUE(file.data.chunks.empty());
  EXPECT_EQ(file.statistics->message_count, 0u);
  EXPECT_EQ(file.summary_offsets.size(), 1u);  // the Statistics group alone
}

TEST(McapWriter, TheDestructorClosesTheFile) {
  const std::string path = temp_path("destructor");
  {
    auto writer = open_writer(path, 1 << 20);
    ASSERT_TRUE(writer);
    write_messages(*writer, {*writer->add_channel(proto_channel("/a", "pkg.A", "fds"))}, 5);
  }
  EXPECT_EQ(check_whole_file(file_bytes(path)).data.messages.size(), 5u);
}

TEST(McapWriter, AChannelWithoutMessagesIsStillInTheDataSection) {
  const std::string path = temp_path("silent");
  auto writer = open_writer(path, 1 << 20);
  ASSERT_TRUE(writer);
  const uint16_t loud = *writer->add_channel(proto_channel("/loud", "pkg.A", "fds-A"));
  const uint16_t silent = *writer->add_channel(proto_channel("/silent", "pkg.S", "fds-S"));
  write_messages(*writer, {loud}, 3);
  ASSERT_TRUE(writer->close().is_ok());
  const test::WholeFile file = check_whole_file(file_bytes(path));  // summary Channels == data Channels
  EXPECT_EQ(file.data.channels.count(silent), 1u);
  EXPECT_EQ(file.statistics->channel_message_counts.at(silent), 0u);
}

TEST(McapWriter, AKilledWritersFileKeepsItsCompleteChunks) {
  const std::string path = temp_path("killed");
  auto writer = open_writer(path, 2048);
  ASSERT_TRUE(writer);
  const uint16_t a = *writer->add_channel(proto_channel("/a", "pkg.A", "fds-A"));
  const uint16_t b = *writer->add_channel(proto_channel("/b", "pkg.B", "fds-B"));
  MessageSource source;
  while (writer->counters().chunks < 3 || source.written().size() % 7 != 3) source.write(*writer, {a, b}, 1);
  const auto& written = source.written();
  const std::string left = file_bytes(path);  // what a process killed now leaves
  EXPECT_EQ(left.size(), writer->counters().bytes_written);

  const test::DataSection data = check_data_section(left, left.size());
  EXPECT_EQ(data.channels.size(), 2u);
  EXPECT_TRUE(data.walk.complete) << "chunks are written whole";
  EXPECT_FALSE(data.data_end);
  EXPECT_EQ(data.chunks.size(), writer->counters().chunks);
  ASSERT_LT(data.messages.size(), written.size()) << "some messages wait in the open chunk";
  EXPECT_TRUE(std::equal(data.messages.begin(), data.messages.end(), written.begin()));

  // Cut inside the last chunk, as a kill during its write(2) would.
  const uint64_t cut = data.chunks.back().offset + data.chunks.back().size / 2;
  const test::DataSection cut_data = check_data_section(left, cut);
  EXPECT_FALSE(cut_data.walk.complete);
  EXPECT_EQ(cut_data.walk.end, data.chunks.back().offset);
  EXPECT_EQ(cut_data.chunks.size(), data.chunks.size() - 1);
  EXPECT_TRUE(std::equal(cut_data.messages.begin(), cut_data.messages.end(), written.begin()));
  ASSERT_TRUE(writer->close().is_ok());
  EXPECT_EQ(check_whole_file(file_bytes(path)).data.messages, written);
}

// The checks above must be able to fail: one corrupted byte anywhere in a
// chunk, the summary or the footer is caught.
TEST(McapWriter, TheFileCheckCatchesCorruption) {
  const std::string path = temp_path("corrupt");
  auto writer = open_writer(path, 1024);
  ASSERT_TRUE(writer);
  write_messages(*writer, {*writer->add_channel(proto_channel("/a", "pkg.A", "fds-A"))}, 40);
  ASSERT_TRUE(writer->close().is_ok());
  const std::string good = file_bytes(path);
  const test::WholeFile file = check_whole_file(good);
  ASSERT_GE(file.data.chunks.size(), 2u);
  EXPECT_TRUE(failures_of(good).empty());
  const auto flipped = [&](uint64_t at) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x01);
    return bad;
  };
  const test::Record& chunk = file.data.chunks[1];
  const auto in_chunk = failures_of(flipped(chunk.offset + chunk.size - 1));
  EXPECT_TRUE(mentions(in_chunk, "uncompressed_crc"));
  EXPECT_TRUE(mentions(in_chunk, "data_section_crc"));
  EXPECT_TRUE(mentions(failures_of(flipped(file.footer.summary_start + 20)), "summary_crc"));
  const auto in_offsets = failures_of(flipped(file.footer.summary_offset_start + 9 + 1));
  EXPECT_TRUE(mentions(in_offsets, "group_start"));
  EXPECT_TRUE(mentions(in_offsets, "summary_crc"));
  EXPECT_TRUE(mentions(failures_of(flipped(good.size() - 1)), "trailing magic"));
}

}  // namespace
}  // namespace actformer::recording
