#pragma once
// An MCAP reader for the tests, written from the specification's byte
// layout (https://mcap.dev/spec) and sharing no code with
// recording/mcap: its own little-endian reads, its own CRC-32, its own
// record structs. Every parse_* takes a record's content and returns
// nothing unless the content is exactly that record (no bytes left over).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace actformer::recording::test {

// CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF).
uint32_t crc32_ieee(std::string_view bytes);

// One record in a byte range: opcode at `offset`, then a uint64 length, then
// `content`. `size` is 9 + the content length.
struct Record {
  uint8_t opcode = 0;
  uint64_t offset = 0;
  uint64_t size = 0;
  std::string_view content;
};

// The records of bytes[from, to), one after another. `complete` is false
// when the range ends inside a record (`end` is where that record starts).
struct RecordWalk {
  std::vector<Record> records;
  uint64_t end = 0;
  bool complete = true;
};
RecordWalk walk_records(std::string_view bytes, uint64_t from, uint64_t to);

struct HeaderRecord {
  std::string profile, library;
};
struct SchemaRecord {
  uint16_t id = 0;
  std::string name, encoding, data;
  bool operator==(const SchemaRecord&) const = default;
};
struct ChannelRecord {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
  bool operator==(const ChannelRecord&) const = default;
};
struct MessageRecord {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::string data;
  bool operator==(const MessageRecord&) const = default;
};
struct ChunkRecord {
  uint64_t message_start_time = 0, message_end_time = 0, uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  std::string_view records;  // into the content parsed
};
struct MessageIndexRecord {
  uint16_t channel_id = 0;
  std::vector<std::pair<uint64_t, uint64_t>> entries;  // log time, offset in the chunk's records
};
struct ChunkIndexRecord {
  uint64_t message_start_time = 0, message_end_time = 0, chunk_start_offset = 0, chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct StatisticsRecord {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  uint64_t message_start_time = 0, message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};
struct SummaryOffsetRecord {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0, group_length = 0;
};
struct FooterRecord {
  uint64_t summary_start = 0, summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

std::optional<HeaderRecord> parse_header(std::string_view content);
std::optional<SchemaRecord> parse_schema(std::string_view content);
std::optional<ChannelRecord> parse_channel(std::string_view content);
std::optional<MessageRecord> parse_message(std::string_view content);
std::optional<ChunkRecord> parse_chunk(std::string_view content);
std::optional<MessageIndexRecord> parse_message_index(std::string_view content);
std::optional<ChunkIndexRecord> parse_chunk_index(std::string_view content);
std::optional<StatisticsRecord> parse_statistics(std::string_view content);
std::optional<SummaryOffsetRecord> parse_summary_offset(std::string_view content);
std::optional<uint32_t> parse_data_end(std::string_view content);  // the data_section_crc
std::optional<FooterRecord> parse_footer(std::string_view content);

}  // namespace actformer::recording::test
