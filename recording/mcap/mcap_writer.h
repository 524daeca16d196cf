#pragma once
// A ChannelSink that records to an MCAP file (https://mcap.dev/spec),
// indexed and uncompressed:
//
//   magic, Header,
//   Chunk (Schema, Channel, Message records), one Message Index per channel
//   with messages in it, ... (repeated),
//   [Schema/Channel records of channels that never got a message],
//   Data End (CRC-32 of every byte before it), Summary: Schemas, Channels,
//   Statistics, Chunk Indexes; Summary Offsets, Footer, magic.
//
// Each chunk is self-contained: a channel's Schema and Channel records are
// written into every chunk before the first message on it there. A chunk is
// closed once its records reach options.chunk_size bytes and is then written
// to the file with its message indexes at once (write(2), no user-space
// buffer), so a process killed mid-run leaves magic, header and whole
// chunks, possibly followed by part of one, which a streaming reader reads
// up to the cut. close() writes the last chunk, the data end, the summary
// and the footer; it is idempotent and the destructor calls it.
//
// Channels sharing a schema (same name, encoding and data) share a schema
// id. Message records get the log time as publish time and a per-channel
// sequence number counting from 0. The first I/O error is kept and returned
// by every later call. Used from one thread; it starts none.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/core/status.h"
#include "recording/channel_sink.h"
#include "recording/mcap/mcap_records.h"

namespace actformer::recording {

struct McapWriterOptions {
  std::string profile;                   // the Header's profile ("" = none)
  std::string library = "actformer-dds";  // the Header's library
  std::size_t chunk_size = 1 << 20;      // uncompressed record bytes after which a chunk is written
};

struct McapWriterCounters {
  uint64_t messages = 0;       // Message records accepted
  uint64_t chunks = 0;         // Chunk records written to the file
  uint64_t bytes_written = 0;  // bytes handed to the file so far
};

class McapWriter final : public ChannelSink {
 public:
  // Creates (or truncates) `path` and writes the magic and the Header;
  // kIo when the file cannot be created or written.
  static Result<std::unique_ptr<McapWriter>> open(const std::string& path, McapWriterOptions options);
  ~McapWriter() override;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // kInvalidArgument for an empty topic, an empty message encoding, a
  // "protobuf" channel whose schema is not "protobuf", a schema encoding
  // without a name, a schema name or data without an encoding, a protobuf
  // schema without data, a topic added twice, more than 65535 channels, or
  // after close(). A schema with an empty encoding means "no schema" (id 0).
  Result<uint16_t> add_channel(const Channel& channel) override;
  // kNotFound for a channel id this writer did not give out;
  // kInvalidArgument after close(); kIo when a chunk cannot be written.
  Status write(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) override;
  // Writes what is left and closes the file. Later calls return ok and do
  // nothing (or the I/O error that stopped the first one).
  Status close();

  const McapWriterCounters& counters() const { return counters_; }

 private:
  struct ChannelState {
    Channel channel;
    uint16_t schema_id = 0;  // 0: no schema
    uint64_t messages = 0;
    bool in_data_section = false;  // written into some chunk (or bare) already
  };
  // The records of the chunk being filled, with what a Chunk Index needs.
  struct OpenChunk {
    std::string records;
    uint64_t message_start_time = 0;
    uint64_t message_end_time = 0;
    std::map<uint16_t, std::vector<mcap::MessageIndexEntry>> message_indexes;  // by channel id
    std::vector<bool> has_schema;   // by schema id: its record is in this chunk
    std::vector<bool> has_channel;  // by channel id
  };

  // The Summary and Summary Offset sections, for a file offset.
  struct SummarySection {
    std::string bytes;
    uint64_t summary_offset_start = 0;  // file offset of the first Summary Offset record
  };

  McapWriter(int fd, std::string path, McapWriterOptions options);
  // The schema's id, 0 for none; a schema seen before keeps its id.
  uint16_t intern_schema(const Schema& schema);
  // The channel's Schema and Channel records, unless the chunk has them.
  void put_channel_in_chunk(uint16_t channel_id);
  // The open chunk (if it has records) and its message indexes, to the file.
  Status write_chunk();
  // Bare Schema and Channel records for channels no chunk holds.
  Status write_unseen_channels();
  mcap::Statistics statistics() const;
  SummarySection summary_section(uint64_t summary_start) const;
  // Data End, summary, summary offsets, footer and the closing magic.
  Status write_summary_and_footer();
  // Hands `bytes` to the file, counting them and extending the data CRC.
  Status append_to_file(std::string_view bytes);

  int fd_;
  std::string path_;
  McapWriterOptions options_;
  McapWriterCounters counters_;
  Status failure_;  // the first I/O error
  bool closed_ = false;
  uint32_t data_crc_ = 0;  // CRC-32 of every byte written so far
  std::vector<Schema> schemas_;         // schema id - 1 -> schema
  std::vector<ChannelState> channels_;  // channel id - 1 -> channel
  std::unordered_map<std::string, uint16_t> channel_ids_;  // by topic
  OpenChunk chunk_;
  std::vector<mcap::ChunkIndex> chunk_indexes_;
  uint64_t message_start_time_ = 0;
  uint64_t message_end_time_ = 0;
};

}  // namespace actformer::recording
