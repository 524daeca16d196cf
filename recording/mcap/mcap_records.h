#pragma once
// The MCAP records McapWriter writes, laid out as the MCAP specification
// (version 0, https://mcap.dev/spec) defines them: every record is a one-byte
// opcode, a uint64 content length and the content; integers are
// little-endian; strings and byte fields carry a uint32 length (a chunk's
// records a uint64 one); arrays and maps carry a uint32 byte length.
//
// Each append_* function appends one whole record to `out`. Nothing here
// does I/O or checks its arguments: McapWriter decides what is valid.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "recording/channel_sink.h"

namespace actformer::recording::mcap {

// The bytes an MCAP file starts and ends with.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Opcode byte plus uint64 content length.
inline constexpr uint64_t kRecordPrefixSize = 9;

// One message's log time and the offset of its Message record from the
// start of its chunk's (uncompressed) records.
struct MessageIndexEntry {
  uint64_t log_time = 0;
  uint64_t offset = 0;
};

// Where a chunk and the Message Index records after it are in the file.
struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;  // the whole Chunk record
  std::map<uint16_t, uint64_t> message_index_offsets;  // channel id -> file offset
  uint64_t message_index_length = 0;
  uint64_t records_size = 0;  // compressed = uncompressed: chunks are not compressed
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

// CRC-32 (zlib's, as the specification asks) of `bytes`, continuing `crc`.
uint32_t crc32_of(std::string_view bytes, uint32_t crc = 0);

void append_header(std::string& out, std::string_view profile, std::string_view library);
void append_schema(std::string& out, uint16_t id, const Schema& schema);
// A channel without metadata (an empty map).
void append_channel(std::string& out, uint16_t id, uint16_t schema_id, const Channel& channel);
// publish_time is the log time: this project has no other.
void append_message(std::string& out, uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                    std::string_view data);
// An uncompressed chunk (compression "") holding `records`.
void append_chunk(std::string& out, uint64_t message_start_time, uint64_t message_end_time,
                  std::string_view records);
void append_message_index(std::string& out, uint16_t channel_id, const std::vector<MessageIndexEntry>& entries);
void append_chunk_index(std::string& out, const ChunkIndex& index);
// No attachments and no metadata records.
void append_statistics(std::string& out, const Statistics& statistics);
void append_summary_offset(std::string& out, Opcode group_opcode, uint64_t group_start, uint64_t group_length);
void append_data_end(std::string& out, uint32_t data_section_crc);
// `summary_crc_so_far` is the CRC-32 of every byte from summary_start up to
// this footer; the footer continues it over its own opcode, length,
// summary_start and summary_offset_start and stores the result.
void append_footer(std::string& out, uint64_t summary_start, uint64_t summary_offset_start,
                   uint32_t summary_crc_so_far);

}  // namespace actformer::recording::mcap
