#include "recording/mcap/mcap_records.h"

#include <zlib.h>

namespace actformer::recording::mcap {
namespace {

template <class T>
void put_le(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
}

void put_u8(std::string& out, uint8_t v) { out.push_back(static_cast<char>(v)); }
void put_u16(std::string& out, uint16_t v) { put_le(out, v); }
void put_u32(std::string& out, uint32_t v) { put_le(out, v); }
void put_u64(std::string& out, uint64_t v) { put_le(out, v); }

// String and uint32-length Bytes share this layout.
void put_string(std::string& out, std::string_view s) {
  put_u32(out, static_cast<uint32_t>(s.size()));
  out.append(s);
}

void put_u16_u64_map(std::string& out, const std::map<uint16_t, uint64_t>& map) {
  put_u32(out, static_cast<uint32_t>(map.size() * (2 + 8)));
  for (const auto& [key, value] : map) {
    put_u16(out, key);
    put_u64(out, value);
  }
}

void put_prefix(std::string& out, Opcode opcode, uint64_t content_length) {
  put_u8(out, static_cast<uint8_t>(opcode));
  put_u64(out, content_length);
}

void put_record(std::string& out, Opcode opcode, std::string_view content) {
  put_prefix(out, opcode, content.size());
  out.append(content);
}

}  // namespace

uint32_t crc32_of(std::string_view bytes, uint32_t crc) {
  // zlib takes a uInt length: feed large inputs in pieces.
  constexpr std::size_t kPiece = 1u << 30;
  while (!bytes.empty()) {
    const std::size_t n = bytes.size() < kPiece ? bytes.size() : kPiece;
    crc = static_cast<uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

void append_header(std::string& out, std::string_view profile, std::string_view library) {
  std::string content;
  put_string(content, profile);
  put_string(content, library);
  put_record(out, Opcode::kHeader, content);
}

void append_schema(std::string& out, uint16_t id, const Schema& schema) {
  std::string content;
  put_u16(content, id);
  put_string(content, schema.name);
  put_string(content, schema.encoding);
  put_string(content, schema.data);
  put_record(out, Opcode::kSchema, content);
}

void append_channel(std::string& out, uint16_t id, uint16_t schema_id, const Channel& channel) {
  std::string content;
  put_u16(content, id);
  put_u16(content, schema_id);
  put_string(content, channel.topic);
  put_string(content, channel.message_encoding);
  put_u32(content, 0);  // metadata: an empty Map<string, string>
  put_record(out, Opcode::kChannel, content);
}

void append_message(std::string& out, uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                    std::string_view data) {
  put_prefix(out, Opcode::kMessage, 2 + 4 + 8 + 8 + data.size());
  put_u16(out, channel_id);
  put_u32(out, sequence);
  put_u64(out, log_time);  // log_time
  put_u64(out, log_time);  // publish_time
  out.append(data);
}

void append_chunk(std::string& out, uint64_t message_start_time, uint64_t message_end_time,
                  std::string_view records) {
  put_prefix(out, Opcode::kChunk, 8 + 8 + 8 + 4 + 4 + 8 + records.size());
  put_u64(out, message_start_time);
  put_u64(out, message_end_time);
  put_u64(out, records.size());  // uncompressed_size
  put_u32(out, crc32_of(records));  // uncompressed_crc
  put_string(out, "");  // compression: none
  put_u64(out, records.size());
  out.append(records);
}

void append_message_index(std::string& out, uint16_t channel_id, const std::vector<MessageIndexEntry>& entries) {
  std::string content;
  put_u16(content, channel_id);
  put_u32(content, static_cast<uint32_t>(entries.size() * (8 + 8)));
  for (const MessageIndexEntry& entry : entries) {
    put_u64(content, entry.log_time);
    put_u64(content, entry.offset);
  }
  put_record(out, Opcode::kMessageIndex, content);
}

void append_chunk_index(std::string& out, const ChunkIndex& index) {
  std::string content;
  put_u64(content, index.message_start_time);
  put_u64(content, index.message_end_time);
  put_u64(content, index.chunk_start_offset);
  put_u64(content, index.chunk_length);
  put_u16_u64_map(content, index.message_index_offsets);
  put_u64(content, index.message_index_length);
  put_string(content, "");  // compression
  put_u64(content, index.records_size);  // compressed_size
  put_u64(content, index.records_size);  // uncompressed_size
  put_record(out, Opcode::kChunkIndex, content);
}

void append_statistics(std::string& out, const Statistics& statistics) {
  std::string content;
  put_u64(content, statistics.message_count);
  put_u16(content, statistics.schema_count);
  put_u32(content, statistics.channel_count);
  put_u32(content, 0);  // attachment_count
  put_u32(content, 0);  // metadata_count
  put_u32(content, statistics.chunk_count);
  put_u64(content, statistics.message_start_time);
  put_u64(content, statistics.message_end_time);
  put_u16_u64_map(content, statistics.channel_message_counts);
  put_record(out, Opcode::kStatistics, content);
}

void append_summary_offset(std::string& out, Opcode group_opcode, uint64_t group_start, uint64_t group_length) {
  std::string content;
  put_u8(content, static_cast<uint8_t>(group_opcode));
  put_u64(content, group_start);
  put_u64(content, group_length);
  put_record(out, Opcode::kSummaryOffset, content);
}

void append_data_end(std::string& out, uint32_t data_section_crc) {
  std::string content;
  put_u32(content, data_section_crc);
  put_record(out, Opcode::kDataEnd, content);
}

void append_footer(std::string& out, uint64_t summary_start, uint64_t summary_offset_start,
                   uint32_t summary_crc_so_far) {
  std::string covered;  // the footer's bytes the summary CRC covers
  put_prefix(covered, Opcode::kFooter, 8 + 8 + 4);
  put_u64(covered, summary_start);
  put_u64(covered, summary_offset_start);
  out.append(covered);
  put_u32(out, crc32_of(covered, summary_crc_so_far));
}

}  // namespace actformer::recording::mcap
