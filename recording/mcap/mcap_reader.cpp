#include "recording/mcap/mcap_reader.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "recording/mcap/mcap_records.h"

namespace actformer::recording {
namespace {

// Little-endian fields off the front of a record's content; every read
// fails (false) rather than run past the end.
class Fields {
 public:
  explicit Fields(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  bool integer(T& out) {
    if (bytes_.size() < sizeof(T)) return false;
    uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(bytes_[i])) << (8 * i);
    out = static_cast<T>(v);
    bytes_.remove_prefix(sizeof(T));
    return true;
  }
  // A uint32-length string or byte field (and a map's or array's bytes).
  bool string(std::string_view& out) {
    uint32_t n = 0;
    if (!integer(n) || bytes_.size() < n) return false;
    out = bytes_.substr(0, n);
    bytes_.remove_prefix(n);
    return true;
  }
  bool string(std::string& out) {
    std::string_view view;
    if (!string(view)) return false;
    out.assign(view);
    return true;
  }
  std::string_view rest() const { return bytes_; }
  bool empty() const { return bytes_.empty(); }

 private:
  std::string_view bytes_;
};

bool same(const Schema& a, const Schema& b) { return a.name == b.name && a.encoding == b.encoding && a.data == b.data; }
bool same(const Channel& a, const Channel& b) {
  return a.topic == b.topic && a.message_encoding == b.message_encoding && same(a.schema, b.schema);
}

}  // namespace

Result<std::unique_ptr<McapReader>> McapReader::open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return Status::io("cannot open MCAP file " + path + ": " + std::strerror(errno));
  std::unique_ptr<McapReader> reader(new McapReader(file, path));
  char magic[mcap::kMagic.size()];
  if (std::fread(magic, 1, sizeof magic, file) != sizeof magic || std::string_view(magic, sizeof magic) != mcap::kMagic) {
    return reader->bad(0, "no MCAP magic");
  }
  reader->offset_ = sizeof magic;
  reader->data_crc_ = mcap::crc32_of(mcap::kMagic);
  auto header = reader->read_record();
  if (!header.is_ok()) return header.status();
  if (!*header || static_cast<uint8_t>(reader->record_[0]) != static_cast<uint8_t>(mcap::Opcode::kHeader)) {
    return reader->bad(sizeof magic, "the first record is no Header");
  }
  Fields content(std::string_view(reader->record_).substr(1));
  std::string profile, library;
  if (!content.string(profile) || !content.string(library) || !content.empty()) return reader->bad(sizeof magic, "a malformed Header");
  return reader;
}

McapReader::~McapReader() { std::fclose(file_); }

Status McapReader::bad(uint64_t offset, const std::string& what) {
  failure_ = Status::invalid_argument("bad MCAP file " + path_ + " at byte " + std::to_string(offset) + ": " + what);
  return failure_;
}

Result<bool> McapReader::read_record() {
  struct stat st {};
  if (::fstat(::fileno(file_), &st) != 0) return Status::io("reading MCAP file " + path_ + ": " + std::strerror(errno));
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  char prefix[mcap::kRecordPrefixSize];
  if (size < offset_ + sizeof prefix || std::fread(prefix, 1, sizeof prefix, file_) != sizeof prefix) {
    truncated_ = true;
    return false;
  }
  uint64_t length = 0;
  Fields(std::string_view(prefix + 1, 8)).integer(length);
  if (length > size - offset_ - sizeof prefix) {  // runs past the file's end: the writer was cut off here
    truncated_ = true;
    return false;
  }
  record_.assign(1, prefix[0]);  // the opcode, then the content
  record_.resize(1 + length);
  if (length > 0 && std::fread(record_.data() + 1, 1, length, file_) != length) {
    return Status::io("reading MCAP file " + path_ + ": short read at byte " + std::to_string(offset_));
  }
  record_offset_ = offset_;
  crc_before_ = data_crc_;
  data_crc_ = mcap::crc32_of(std::string_view(record_).substr(1), mcap::crc32_of(std::string_view(prefix, sizeof prefix), data_crc_));
  offset_ += sizeof prefix + length;
  ++counters_.records;
  return true;
}

Result<std::optional<McapMessage>> McapReader::next() {
  if (!failure_.is_ok()) return failure_;
  while (!done_) {
    message_.reset();
    if (!pending_.empty()) {
      Fields prefix(pending_);
      uint8_t opcode = 0;
      uint64_t length = 0;
      if (!prefix.integer(opcode) || !prefix.integer(length) || length > prefix.rest().size()) {
        return bad(pending_offset_, "a record inside a chunk runs past the chunk's end");
      }
      const uint64_t at = pending_offset_;
      pending_.remove_prefix(mcap::kRecordPrefixSize);
      pending_offset_ += mcap::kRecordPrefixSize + length;
      const std::string_view content = pending_.substr(0, length);
      pending_.remove_prefix(length);
      if (Status s = take(opcode, content, at); !s.is_ok()) return s;
    } else {
      auto read = read_record();
      if (!read.is_ok()) return read.status();
      if (!*read) {
        done_ = true;
        break;
      }
      const uint64_t at = record_offset_;
      const auto opcode = static_cast<uint8_t>(record_[0]);
      if (opcode == static_cast<uint8_t>(mcap::Opcode::kDataEnd)) {
        Fields fields(std::string_view(record_).substr(1));
        uint32_t crc = 0;
        if (!fields.integer(crc) || !fields.empty()) return bad(at, "a malformed Data End");
        if (crc != 0 && crc != crc_before_) return bad(at, "the data section's CRC-32 does not match its Data End");
        done_ = true;
        break;
      }
      if (Status s = take(opcode, std::string_view(record_).substr(1), at); !s.is_ok()) return s;
    }
    if (message_) {
      ++counters_.messages;
      return std::move(message_);
    }
  }
  return std::optional<McapMessage>{};
}

Status McapReader::take(uint8_t opcode, std::string_view content, uint64_t offset) {
  switch (static_cast<mcap::Opcode>(opcode)) {
    case mcap::Opcode::kChunk:
      return take_chunk(content, offset);
    case mcap::Opcode::kSchema:
      return take_schema(content, offset);
    case mcap::Opcode::kChannel:
      return take_channel(content, offset);
    case mcap::Opcode::kMessage:
      return take_message(content, offset);
    case mcap::Opcode::kHeader:
      return bad(offset, "a second Header");
    default:
      return Status::ok();  // message indexes and anything unknown: skipped
  }
}

Status McapReader::take_chunk(std::string_view content, uint64_t offset) {
  if (!pending_.empty()) return bad(offset, "a chunk inside a chunk");
  Fields fields(content);
  uint64_t start = 0, end = 0, uncompressed_size = 0, records_size = 0;
  uint32_t crc = 0;
  std::string_view compression;
  if (!fields.integer(start) || !fields.integer(end) || !fields.integer(uncompressed_size) || !fields.integer(crc) ||
      !fields.string(compression) || !fields.integer(records_size)) {
    return bad(offset, "a malformed Chunk");
  }
  if (!compression.empty()) return bad(offset, "a chunk compressed with \"" + std::string(compression) + "\" (only uncompressed ones are read)");
  if (records_size != fields.rest().size() || uncompressed_size != records_size) {
    return bad(offset, "a chunk whose sizes do not match its records");
  }
  chunk_records_.assign(fields.rest());
  if (crc != 0 && mcap::crc32_of(chunk_records_) != crc) return bad(offset, "a chunk whose CRC-32 does not match its records");
  pending_ = chunk_records_;
  pending_offset_ = offset + mcap::kRecordPrefixSize + (content.size() - records_size);
  ++counters_.chunks;
  return Status::ok();
}

Status McapReader::take_schema(std::string_view content, uint64_t offset) {
  Fields fields(content);
  uint16_t id = 0;
  Schema schema;
  if (!fields.integer(id) || !fields.string(schema.name) || !fields.string(schema.encoding) || !fields.string(schema.data) || !fields.empty()) {
    return bad(offset, "a malformed Schema");
  }
  if (id == 0) return bad(offset, "a Schema with id 0");
  const auto [it, added] = schemas_.try_emplace(id, schema);
  if (!added && !same(it->second, schema)) return bad(offset, "schema " + std::to_string(id) + " defined twice differently");
  return Status::ok();
}

Status McapReader::take_channel(std::string_view content, uint64_t offset) {
  Fields fields(content);
  uint16_t id = 0, schema_id = 0;
  Channel channel;
  std::string_view metadata;
  if (!fields.integer(id) || !fields.integer(schema_id) || !fields.string(channel.topic) || !fields.string(channel.message_encoding) ||
      !fields.string(metadata) || !fields.empty()) {
    return bad(offset, "a malformed Channel");
  }
  if (schema_id != 0) {
    const auto schema = schemas_.find(schema_id);
    if (schema == schemas_.end()) return bad(offset, "channel " + channel.topic + " on schema " + std::to_string(schema_id) + ", not defined before it");
    channel.schema = schema->second;
  }
  const auto [it, added] = channels_.try_emplace(id, channel);
  if (!added && !same(it->second, channel)) return bad(offset, "channel " + std::to_string(id) + " defined twice differently");
  return Status::ok();
}

Status McapReader::take_message(std::string_view content, uint64_t offset) {
  Fields fields(content);
  McapMessage message;
  if (!fields.integer(message.channel_id) || !fields.integer(message.sequence) || !fields.integer(message.log_time) ||
      !fields.integer(message.publish_time)) {
    return bad(offset, "a malformed Message");
  }
  if (channels_.count(message.channel_id) == 0) {
    return bad(offset, "a message on channel " + std::to_string(message.channel_id) + ", not defined before it");
  }
  message.data.assign(fields.rest());
  message_ = std::move(message);
  return Status::ok();
}

}  // namespace actformer::recording
