#include "recording/mcap/mcap_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <limits>

namespace actformer::recording {
namespace {

Status check_schema(const Channel& channel) {
  const Schema& schema = channel.schema;
  const std::string where = "channel " + channel.topic + ": ";
  if (channel.message_encoding == "protobuf" && schema.encoding != "protobuf") {
    return Status::invalid_argument(where + "protobuf messages need a \"protobuf\" schema, not \"" +
                                    schema.encoding + "\"");
  }
  if (schema.encoding.empty() && !(schema.name.empty() && schema.data.empty())) {
    return Status::invalid_argument(where + "a schema name or data without a schema encoding");
  }
  if (!schema.encoding.empty() && schema.name.empty()) {
    return Status::invalid_argument(where + "schema encoding \"" + schema.encoding + "\" without a schema name");
  }
  if (schema.encoding == "protobuf" && schema.data.empty()) {
    return Status::invalid_argument(where + "protobuf schema " + schema.name + " has no FileDescriptorSet");
  }
  return Status::ok();
}

Status check_channel(const Channel& channel) {
  if (channel.topic.empty()) return Status::invalid_argument("channel topic is empty");
  if (channel.message_encoding.empty()) {
    return Status::invalid_argument("channel " + channel.topic + ": message encoding is empty");
  }
  return check_schema(channel);
}

bool same_schema(const Schema& a, const Schema& b) {
  return a.name == b.name && a.encoding == b.encoding && a.data == b.data;
}

// Marks `id` in `seen`; false when it was marked already.
bool mark(std::vector<bool>& seen, uint16_t id) {
  if (seen.size() <= id) seen.resize(std::size_t{id} + 1, false);
  if (seen[id]) return false;
  seen[id] = true;
  return true;
}

// Widens [start, end] to hold `time`; `first` when the range is still empty.
void widen(uint64_t& start, uint64_t& end, bool first, uint64_t time) {
  start = first ? time : std::min(start, time);
  end = first ? time : std::max(end, time);
}

}  // namespace

Result<std::unique_ptr<McapWriter>> McapWriter::open(const std::string& path, McapWriterOptions options) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::io("cannot create MCAP file " + path + ": " + std::strerror(errno));
  std::unique_ptr<McapWriter> writer(new McapWriter(fd, path, std::move(options)));
  std::string start(mcap::kMagic);
  mcap::append_header(start, writer->options_.profile, writer->options_.library);
  if (Status status = writer->append_to_file(start); !status.is_ok()) return status;
  return writer;
}

McapWriter::McapWriter(int fd, std::string path, McapWriterOptions options)
    : fd_(fd), path_(std::move(path)), options_(std::move(options)) {}

McapWriter::~McapWriter() { (void)close(); }

Result<uint16_t> McapWriter::add_channel(const Channel& channel) {
  if (!failure_.is_ok()) return failure_;
  if (closed_) return Status::invalid_argument("add_channel after close: " + channel.topic);
  if (Status status = check_channel(channel); !status.is_ok()) return status;
  if (channel_ids_.count(channel.topic) != 0) return Status::invalid_argument("topic added twice: " + channel.topic);
  if (channels_.size() >= std::numeric_limits<uint16_t>::max()) {
    return Status::invalid_argument("no channel id left for " + channel.topic);
  }
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  channels_.push_back(ChannelState{channel, intern_schema(channel.schema)});
  channel_ids_.emplace(channel.topic, id);
  return id;
}

Status McapWriter::write(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) {
  if (!failure_.is_ok()) return failure_;
  if (closed_) return Status::invalid_argument("write after close");
  if (channel_id == 0 || channel_id > channels_.size()) {
    return Status::not_found("no channel with id " + std::to_string(channel_id));
  }
  put_channel_in_chunk(channel_id);
  ChannelState& state = channels_[channel_id - 1];
  const uint64_t offset = chunk_.records.size();
  mcap::append_message(chunk_.records, channel_id, static_cast<uint32_t>(state.messages), log_time_ns, payload);
  widen(chunk_.message_start_time, chunk_.message_end_time, chunk_.message_indexes.empty(), log_time_ns);
  widen(message_start_time_, message_end_time_, counters_.messages == 0, log_time_ns);
  chunk_.message_indexes[channel_id].push_back({log_time_ns, offset});
  ++state.messages;
  ++counters_.messages;
  if (chunk_.records.size() >= options_.chunk_size) return write_chunk();
  return Status::ok();
}

Status McapWriter::close() {
  if (closed_) return failure_;
  closed_ = true;
  Status status = failure_.is_ok() ? write_chunk() : failure_;
  if (status.is_ok()) status = write_unseen_channels();
  if (status.is_ok()) status = write_summary_and_footer();
  if (::close(fd_) != 0 && status.is_ok()) {
    status = Status::io("closing MCAP file " + path_ + ": " + std::strerror(errno));
  }
  fd_ = -1;
  if (!status.is_ok()) failure_ = status;
  return status;
}

uint16_t McapWriter::intern_schema(const Schema& schema) {
  if (schema.encoding.empty()) return 0;
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    if (same_schema(schemas_[i], schema)) return static_cast<uint16_t>(i + 1);
  }
  schemas_.push_back(schema);
  return static_cast<uint16_t>(schemas_.size());
}

void McapWriter::put_channel_in_chunk(uint16_t channel_id) {
  ChannelState& state = channels_[channel_id - 1];
  if (state.schema_id != 0 && mark(chunk_.has_schema, state.schema_id)) {
    mcap::append_schema(chunk_.records, state.schema_id, schemas_[state.schema_id - 1]);
  }
  if (mark(chunk_.has_channel, channel_id)) {
    mcap::append_channel(chunk_.records, channel_id, state.schema_id, state.channel);
  }
  state.in_data_section = true;
}

Status McapWriter::write_chunk() {
  if (chunk_.records.empty()) return Status::ok();
  mcap::ChunkIndex index;
  index.message_start_time = chunk_.message_start_time;
  index.message_end_time = chunk_.message_end_time;
  index.chunk_start_offset = counters_.bytes_written;
  index.records_size = chunk_.records.size();
  std::string bytes;
  mcap::append_chunk(bytes, chunk_.message_start_time, chunk_.message_end_time, chunk_.records);
  index.chunk_length = bytes.size();
  for (auto& [channel_id, entries] : chunk_.message_indexes) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.log_time < b.log_time; });
    index.message_index_offsets[channel_id] = index.chunk_start_offset + bytes.size();
    mcap::append_message_index(bytes, channel_id, entries);
  }
  index.message_index_length = bytes.size() - index.chunk_length;
  chunk_ = OpenChunk{};
  if (Status status = append_to_file(bytes); !status.is_ok()) return status;
  chunk_indexes_.push_back(std::move(index));
  ++counters_.chunks;
  return Status::ok();
}

Status McapWriter::write_unseen_channels() {
  std::string bytes;
  std::vector<bool> schema_written;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    ChannelState& state = channels_[i];
    if (state.in_data_section) continue;
    if (state.schema_id != 0 && mark(schema_written, state.schema_id)) {
      mcap::append_schema(bytes, state.schema_id, schemas_[state.schema_id - 1]);
    }
    mcap::append_channel(bytes, static_cast<uint16_t>(i + 1), state.schema_id, state.channel);
    state.in_data_section = true;
  }
  return append_to_file(bytes);
}

mcap::Statistics McapWriter::statistics() const {
  mcap::Statistics statistics;
  statistics.message_count = counters_.messages;
  statistics.schema_count = static_cast<uint16_t>(schemas_.size());
  statistics.channel_count = static_cast<uint32_t>(channels_.size());
  statistics.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  statistics.message_start_time = message_start_time_;
  statistics.message_end_time = message_end_time_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    statistics.channel_message_counts[static_cast<uint16_t>(i + 1)] = channels_[i].messages;
  }
  return statistics;
}

McapWriter::SummarySection McapWriter::summary_section(uint64_t summary_start) const {
  SummarySection section;
  std::string& out = section.bytes;
  std::vector<std::pair<mcap::Opcode, std::pair<uint64_t, uint64_t>>> groups;  // opcode, start, length
  auto group = [&](mcap::Opcode opcode, const std::function<void()>& append_records) {
    const std::size_t begin = out.size();
    append_records();
    if (out.size() > begin) groups.push_back({opcode, {summary_start + begin, out.size() - begin}});
  };
  group(mcap::Opcode::kSchema, [&] {
    for (std::size_t i = 0; i < schemas_.size(); ++i) mcap::append_schema(out, static_cast<uint16_t>(i + 1), schemas_[i]);
  });
  group(mcap::Opcode::kChannel, [&] {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      mcap::append_channel(out, static_cast<uint16_t>(i + 1), channels_[i].schema_id, channels_[i].channel);
    }
  });
  group(mcap::Opcode::kStatistics, [&] { mcap::append_statistics(out, statistics()); });
  group(mcap::Opcode::kChunkIndex, [&] {
    for (const mcap::ChunkIndex& index : chunk_indexes_) mcap::append_chunk_index(out, index);
  });
  section.summary_offset_start = summary_start + out.size();
  for (const auto& [opcode, span] : groups) mcap::append_summary_offset(out, opcode, span.first, span.second);
  return section;
}

Status McapWriter::write_summary_and_footer() {
  std::string tail;
  mcap::append_data_end(tail, data_crc_);  // data_crc_ covers every byte before the Data End
  const uint64_t summary_start = counters_.bytes_written + tail.size();
  const SummarySection summary = summary_section(summary_start);
  tail += summary.bytes;
  mcap::append_footer(tail, summary_start, summary.summary_offset_start, mcap::crc32_of(summary.bytes));
  tail.append(mcap::kMagic);
  return append_to_file(tail);
}

Status McapWriter::append_to_file(std::string_view bytes) {
  data_crc_ = mcap::crc32_of(bytes, data_crc_);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failure_ = Status::io("writing MCAP file " + path_ + ": " + std::strerror(n < 0 ? errno : EIO));
      return failure_;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
    counters_.bytes_written += static_cast<uint64_t>(n);
  }
  return Status::ok();
}

}  // namespace actformer::recording
