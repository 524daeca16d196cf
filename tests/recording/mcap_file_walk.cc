#include "tests/recording/mcap_file_walk.h"

#include <array>

namespace actformer::recording::test {
namespace {

// Little-endian reads; any read past the end makes the cursor bad for good.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}

  uint64_t uint(int width) {
    if (!has(static_cast<uint64_t>(width))) return 0;
    uint64_t value = 0;
    for (int i = 0; i < width; ++i) value |= uint64_t{static_cast<uint8_t>(bytes_[pos_ + i])} << (8 * i);
    pos_ += static_cast<uint64_t>(width);
    return value;
  }
  uint8_t u8() { return static_cast<uint8_t>(uint(1)); }
  uint16_t u16() { return static_cast<uint16_t>(uint(2)); }
  uint32_t u32() { return static_cast<uint32_t>(uint(4)); }
  uint64_t u64() { return uint(8); }
  std::string_view take(uint64_t n) {
    if (!has(n)) return {};
    std::string_view out = bytes_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  std::string string() { return std::string(take(u32())); }  // also uint32-prefixed Bytes
  // A uint32 byte length, then that many bytes for a nested cursor.
  Cursor sized() {
    const std::string_view inner = take(u32());
    Cursor cursor(inner);
    cursor.good_ = good_;
    return cursor;
  }
  bool good() const { return good_; }
  bool done() const { return good_ && pos_ == bytes_.size(); }
  // Whether `inner`, made by sized(), read everything and stayed good.
  bool absorb(const Cursor& inner) { return good_ = good_ && inner.done(); }

 private:
  bool has(uint64_t n) {
    if (good_ && n <= bytes_.size() - pos_) return true;
    good_ = false;
    return false;
  }

  std::string_view bytes_;
  uint64_t pos_ = 0;
  bool good_ = true;
};

template <class T>
std::optional<T> if_exact(const Cursor& cursor, T value) {
  if (!cursor.done()) return std::nullopt;
  return value;
}

std::map<uint16_t, uint64_t> u16_u64_map(Cursor& cursor) {
  std::map<uint16_t, uint64_t> map;
  Cursor entries = cursor.sized();
  while (entries.good() && !entries.done()) {
    const uint16_t key = entries.u16();
    map[key] = entries.u64();
  }
  cursor.absorb(entries);
  return map;
}

}  // namespace

uint32_t crc32_ieee(std::string_view bytes) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (char ch : bytes) crc = table[(crc ^ static_cast<uint8_t>(ch)) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

RecordWalk walk_records(std::string_view bytes, uint64_t from, uint64_t to) {
  RecordWalk walk;
  uint64_t pos = from;
  while (pos < to) {
    if (to - pos < 9) break;
    Cursor prefix(bytes.substr(pos, 9));
    Record record;
    record.opcode = prefix.u8();
    const uint64_t length = prefix.u64();
    if (length > to - pos - 9) break;
    record.offset = pos;
    record.size = 9 + length;
    record.content = bytes.substr(pos + 9, length);
    walk.records.push_back(record);
    pos += record.size;
  }
  walk.end = pos;
  walk.complete = pos == to;
  return walk;
}

std::optional<HeaderRecord> parse_header(std::string_view content) {
  Cursor c(content);
  HeaderRecord r;
  r.profile = c.string();
  r.library = c.string();
  return if_exact(c, r);
}

std::optional<SchemaRecord> parse_schema(std::string_view content) {
  Cursor c(content);
  SchemaRecord r;
  r.id = c.u16();
  r.name = c.string();
  r.encoding = c.string();
  r.data = c.string();
  return if_exact(c, r);
}

std::optional<ChannelRecord> parse_channel(std::string_view content) {
  Cursor c(content);
  ChannelRecord r;
  r.id = c.u16();
  r.schema_id = c.u16();
  r.topic = c.string();
  r.message_encoding = c.string();
  Cursor metadata = c.sized();
  while (metadata.good() && !metadata.done()) {
    std::string key = metadata.string();
    r.metadata[key] = metadata.string();
  }
  c.absorb(metadata);
  return if_exact(c, r);
}

std::optional<MessageRecord> parse_message(std::string_view content) {
  Cursor c(content);
  MessageRecord r;
  r.channel_id = c.u16();
  r.sequence = c.u32();
  r.log_time = c.u64();
  r.publish_time = c.u64();
  if (!c.good()) return std::nullopt;
  r.data = std::string(content.substr(2 + 4 + 8 + 8));
  return r;
}

std::optional<ChunkRecord> parse_chunk(std::string_view content) {
  Cursor c(content);
  ChunkRecord r;
  r.message_start_time = c.u64();
  r.message_end_time = c.u64();
  r.uncompressed_size = c.u64();
  r.uncompressed_crc = c.u32();
  r.compression = c.string();
  r.records = c.take(c.u64());
  return if_exact(c, r);
}

std::optional<MessageIndexRecord> parse_message_index(std::string_view content) {
  Cursor c(content);
  MessageIndexRecord r;
  r.channel_id = c.u16();
  Cursor entries = c.sized();
  while (entries.good() && !entries.done()) {
    const uint64_t log_time = entries.u64();
    r.entries.emplace_back(log_time, entries.u64());
  }
  c.absorb(entries);
  return if_exact(c, r);
}

std::optional<ChunkIndexRecord> parse_chunk_index(std::string_view content) {
  Cursor c(content);
  ChunkIndexRecord r;
  r.message_start_time = c.u64();
  r.message_end_time = c.u64();
  r.chunk_start_offset = c.u64();
  r.chunk_length = c.u64();
  r.message_index_offsets = u16_u64_map(c);
  r.message_index_length = c.u64();
  r.compression = c.string();
  r.compressed_size = c.u64();
  r.uncompressed_size = c.u64();
  return if_exact(c, r);
}

std::optional<StatisticsRecord> parse_statistics(std::string_view content) {
  Cursor c(content);
  StatisticsRecord r;
  r.message_count = c.u64();
  r.schema_count = c.u16();
  r.channel_count = c.u32();
  r.attachment_count = c.u32();
  r.metadata_count = c.u32();
  r.chunk_count = c.u32();
  r.message_start_time = c.u64();
  r.message_end_time = c.u64();
  r.channel_message_counts = u16_u64_map(c);
  return if_exact(c, r);
}

std::optional<SummaryOffsetRecord> parse_summary_offset(std::string_view content) {
  Cursor c(content);
  SummaryOffsetRecord r;
  r.group_opcode = c.u8();
  r.group_start = c.u64();
  r.group_length = c.u64();
  return if_exact(c, r);
}

std::optional<uint32_t> parse_data_end(std::string_view content) {
  Cursor c(content);
  const uint32_t crc = c.u32();
  return if_exact(c, crc);
}

std::optional<FooterRecord> parse_footer(std::string_view content) {
  Cursor c(content);
  FooterRecord r;
  r.summary_start = c.u64();
  r.summary_offset_start = c.u64();
  r.summary_crc = c.u32();
  return if_exact(c, r);
}

}  // namespace actformer::recording::test
