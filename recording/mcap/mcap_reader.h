#pragma once
// A reader of our own MCAP output (McapWriter: uncompressed chunks), for
// merging recordings (mcap_merge.h). It reads the data section from the
// start, in file order, one chunk in memory at a time, and yields its
// messages with their channels; it does not read the summary.
//
// The file is checked at this boundary, and a bad one is an error
// (kInvalidArgument) naming the file, the byte offset and what is wrong:
// no MCAP magic or Header first, a record whose length runs past its chunk,
// a compressed chunk, a chunk whose size or CRC-32 does not match its
// records, a record whose content is shorter or longer than its fields, a
// message on a channel (or a channel on a schema) not defined before it, an
// id defined twice differently, a Data End whose CRC does not match the
// bytes before it. Unknown opcodes are skipped, as the specification asks.
//
// A file that ends inside a record or before its Data End (a recorder
// killed mid-run) is no error: the messages of its whole records are
// yielded, then the end, and truncated() says so. A chunk cut short yields
// none of its messages (its CRC cannot be checked).

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/core/status.h"
#include "recording/channel_sink.h"

namespace actformer::recording {

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::string data;
};

struct McapReaderCounters {
  uint64_t records = 0;   // top-level records read whole
  uint64_t chunks = 0;    // chunks read and checked
  uint64_t messages = 0;  // messages yielded
};

class McapReader {
 public:
  // Opens `path` and checks its magic and Header; kIo when it cannot be
  // read, kInvalidArgument when it is no MCAP file.
  static Result<std::unique_ptr<McapReader>> open(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // The next message in file order; nullopt at the end of the data section
  // (or of a truncated file); the error of a bad file (and every later call
  // returns it again).
  Result<std::optional<McapMessage>> next();
  // Every channel defined so far, by id, with its schema.
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  bool truncated() const { return truncated_; }
  const McapReaderCounters& counters() const { return counters_; }
  const std::string& path() const { return path_; }

 private:
  McapReader(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {}
  Status bad(uint64_t offset, const std::string& what);
  // Reads the next top-level record into record_; false at the end of the
  // file or inside a cut record (truncated_ set).
  Result<bool> read_record();
  // Handles one record (top level, or inside a chunk at `offset`).
  Status take(uint8_t opcode, std::string_view content, uint64_t offset);
  Status take_chunk(std::string_view content, uint64_t offset);
  Status take_schema(std::string_view content, uint64_t offset);
  Status take_channel(std::string_view content, uint64_t offset);
  Status take_message(std::string_view content, uint64_t offset);

  std::FILE* file_;
  std::string path_;
  uint64_t offset_ = 0;         // of the next top-level record
  uint64_t record_offset_ = 0;  // of the current one
  uint32_t data_crc_ = 0;       // CRC-32 of every byte before offset_
  uint32_t crc_before_ = 0;     // ... and before record_offset_
  std::string record_;      // the current top-level record's content
  std::string chunk_records_;
  std::string_view pending_;  // the current chunk's records not yet taken
  uint64_t pending_offset_ = 0;  // file offset of pending_'s first byte
  std::optional<McapMessage> message_;  // set by take_message
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  bool done_ = false, truncated_ = false;
  Status failure_;
  McapReaderCounters counters_;
};

}  // namespace actformer::recording
