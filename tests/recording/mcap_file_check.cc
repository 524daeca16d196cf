#include "tests/recording/mcap_file_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace actformer::recording::test {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
enum : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Keeps `record` under its id; a second record with that id must be identical.
template <class T>
void remember(std::map<uint16_t, T>& seen, const T& record, const char* what) {
  auto [it, inserted] = seen.emplace(record.id, record);
  EXPECT_TRUE(inserted || it->second == record) << "two different " << what << " records with id " << record.id;
}

void check_message_indexes(const std::map<uint64_t, MessageRecord>& by_offset, const std::vector<Record>& indexes) {
  std::map<uint16_t, std::size_t> per_channel;
  for (const auto& [offset, message] : by_offset) ++per_channel[message.channel_id];
  std::set<uint16_t> indexed;
  for (const Record& record : indexes) {
    const auto index = parse_message_index(record.content);
    if (!index) {
      ADD_FAILURE() << "the Message Index at " << record.offset << " does not parse";
      continue;
    }
    EXPECT_TRUE(indexed.insert(index->channel_id).second) << "two Message Indexes for channel " << index->channel_id;
    EXPECT_EQ(index->entries.size(), per_channel[index->channel_id]) << "Message Index entries, channel "
                                                                     << index->channel_id;
    for (const auto& [log_time, offset] : index->entries) {
      const auto it = by_offset.find(offset);
      if (it == by_offset.end()) {
        ADD_FAILURE() << "a Message Index entry points at no Message record (offset " << offset << ")";
        continue;
      }
      EXPECT_EQ(it->second.channel_id, index->channel_id) << "Message Index entry's channel";
      EXPECT_EQ(it->second.log_time, log_time) << "Message Index entry's log_time";
    }
  }
  for (const auto& [channel_id, n] : per_channel) EXPECT_EQ(indexed.count(channel_id), 1u) << "no Message Index for " << channel_id;
}

void check_chunk(const Record& record, const std::vector<Record>& indexes, DataSection& data) {
  const auto chunk = parse_chunk(record.content);
  if (!chunk) {
    ADD_FAILURE() << "the Chunk at " << record.offset << " does not parse";
    return;
  }
  EXPECT_EQ(chunk->compression, "") << "chunk compression";
  EXPECT_EQ(chunk->uncompressed_size, chunk->records.size()) << "chunk uncompressed_size";
  EXPECT_EQ(chunk->uncompressed_crc, crc32_ieee(chunk->records)) << "uncompressed_crc of the chunk at " << record.offset;
  const RecordWalk inner = walk_records(chunk->records, 0, chunk->records.size());
  EXPECT_TRUE(inner.complete) << "the chunk's records end inside a record";
  std::set<uint16_t> schemas, channels;
  std::map<uint64_t, MessageRecord> by_offset;
  uint64_t start = UINT64_MAX, end = 0;
  for (const Record& r : inner.records) {
    if (r.opcode == kSchema && parse_schema(r.content)) {
      schemas.insert(parse_schema(r.content)->id);
      remember(data.schemas, *parse_schema(r.content), "Schema");
    } else if (r.opcode == kChannel && parse_channel(r.content)) {
      const ChannelRecord channel = *parse_channel(r.content);
      EXPECT_TRUE(channel.schema_id == 0 || schemas.count(channel.schema_id)) << "a Channel before its Schema in a chunk";
      channels.insert(channel.id);
      remember(data.channels, channel, "Channel");
    } else if (r.opcode == kMessage && parse_message(r.content)) {
      const MessageRecord message = *parse_message(r.content);
      EXPECT_EQ(channels.count(message.channel_id), 1u) << "a Message before its Channel in its chunk";
      EXPECT_EQ(message.publish_time, message.log_time);
      start = std::min(start, message.log_time);
      end = std::max(end, message.log_time);
      by_offset[r.offset] = message;
      data.messages.push_back(message);
    } else {
      ADD_FAILURE() << "a record with opcode " << int{r.opcode} << " that does not parse or belong in a chunk";
    }
  }
  if (by_offset.empty()) start = 0;
  EXPECT_EQ(chunk->message_start_time, start) << "chunk message_start_time";
  EXPECT_EQ(chunk->message_end_time, end) << "chunk message_end_time";
  check_message_indexes(by_offset, indexes);
}

// Summary groups (no opcode in two groups, Channels before Statistics) and
// the Summary Offsets that must point at exactly them.
void check_summary(const std::vector<Record>& summary, WholeFile& file) {
  std::size_t first_offset = 0;
  std::vector<uint8_t> order;
  std::map<uint8_t, std::pair<uint64_t, uint64_t>> spans;  // opcode -> start, length
  for (; first_offset < summary.size() && summary[first_offset].opcode != kSummaryOffset; ++first_offset) {
    const Record& r = summary[first_offset];
    if (order.empty() || order.back() != r.opcode) {
      EXPECT_EQ(spans.count(r.opcode), 0u) << "opcode " << int{r.opcode} << " in two summary groups";
      order.push_back(r.opcode);
      spans[r.opcode] = {r.offset, 0};
    }
    spans[r.opcode].second += r.size;
    if (r.opcode == kSchema && parse_schema(r.content)) remember(file.summary_schemas, *parse_schema(r.content), "Schema");
    else if (r.opcode == kChannel && parse_channel(r.content)) remember(file.summary_channels, *parse_channel(r.content), "Channel");
    else if (r.opcode == kChunkIndex && parse_chunk_index(r.content)) file.chunk_indexes.push_back(*parse_chunk_index(r.content));
    else if (r.opcode == kStatistics && !file.statistics) file.statistics = parse_statistics(r.content);
    else ADD_FAILURE() << "a summary record with opcode " << int{r.opcode} << " that does not parse or belong there";
  }
  const auto position = [&](uint8_t op) { return std::find(order.begin(), order.end(), op) - order.begin(); };
  if (spans.count(kChannel)) {
    EXPECT_LT(position(kChannel), position(kStatistics)) << "Channels must come before Statistics";
  }
  EXPECT_EQ(file.footer.summary_offset_start, first_offset < summary.size() ? summary[first_offset].offset : 0)
      << "summary_offset_start";
  for (std::size_t i = first_offset; i < summary.size(); ++i) {
    const auto offset = parse_summary_offset(summary[i].content);
    if (summary[i].opcode != kSummaryOffset || !offset) {
      ADD_FAILURE() << "a record other than a Summary Offset in the summary offset section";
      continue;
    }
    file.summary_offsets.push_back(*offset);
    const auto span = spans.find(offset->group_opcode);
    if (span == spans.end()) {
      ADD_FAILURE() << "a Summary Offset for opcode " << int{offset->group_opcode} << ", which has no group";
      continue;
    }
    EXPECT_EQ(offset->group_start, span->second.first) << "group_start of opcode " << int{offset->group_opcode};
    EXPECT_EQ(offset->group_length, span->second.second) << "group_length of opcode " << int{offset->group_opcode};
  }
  EXPECT_EQ(file.summary_offsets.size(), spans.size()) << "one Summary Offset per summary group";
}

void check_chunk_indexes(const WholeFile& file) {
  const auto& records = file.data.walk.records;
  EXPECT_EQ(file.chunk_indexes.size(), file.data.chunks.size()) << "one Chunk Index per chunk";
  for (std::size_t i = 0; i < std::min(file.chunk_indexes.size(), file.data.chunks.size()); ++i) {
    const ChunkIndexRecord& index = file.chunk_indexes[i];
    const Record& record = file.data.chunks[i];
    const ChunkRecord chunk = parse_chunk(record.content).value_or(ChunkRecord{});
    EXPECT_EQ(index.chunk_start_offset, record.offset) << "chunk_start_offset of chunk " << i;
    EXPECT_EQ(index.chunk_length, record.size) << "chunk_length of chunk " << i;
    EXPECT_EQ(index.message_start_time, chunk.message_start_time);
    EXPECT_EQ(index.message_end_time, chunk.message_end_time);
    EXPECT_EQ(index.compression, chunk.compression);
    EXPECT_EQ(index.compressed_size, chunk.records.size());
    EXPECT_EQ(index.uncompressed_size, chunk.uncompressed_size);
    std::map<uint16_t, uint64_t> offsets;
    uint64_t length = 0;
    auto it = std::find_if(records.begin(), records.end(), [&](const Record& r) { return r.offset == record.offset; });
    for (++it; it != records.end() && it->opcode == kMessageIndex; ++it) {
      offsets[parse_message_index(it->content).value_or(MessageIndexRecord{}).channel_id] = it->offset;
      length += it->size;
    }
    EXPECT_EQ(index.message_index_offsets, offsets) << "message_index_offsets of chunk " << i;
    EXPECT_EQ(index.message_index_length, length) << "message_index_length of chunk " << i;
  }
}

void check_statistics(const WholeFile& file) {
  if (!file.statistics) {
    ADD_FAILURE() << "no Statistics record that parses";
    return;
  }
  const StatisticsRecord& s = *file.statistics;
  const auto& messages = file.data.messages;
  EXPECT_EQ(s.message_count, messages.size());
  EXPECT_EQ(s.schema_count, file.summary_schemas.size());
  EXPECT_EQ(s.channel_count, file.summary_channels.size());
  EXPECT_EQ(s.chunk_count, file.data.chunks.size());
  EXPECT_EQ(s.attachment_count + s.metadata_count, 0u);
  std::map<uint16_t, uint64_t> counts;
  for (const auto& [id, channel] : file.summary_channels) counts[id] = 0;
  uint64_t start = messages.empty() ? 0 : UINT64_MAX, end = 0;
  for (const MessageRecord& m : messages) {
    ++counts[m.channel_id];
    start = std::min(start, m.log_time);
    end = std::max(end, m.log_time);
  }
  EXPECT_EQ(s.channel_message_counts, counts) << "channel_message_counts";
  EXPECT_EQ(s.message_start_time, start);
  EXPECT_EQ(s.message_end_time, end);
}

}  // namespace

DataSection check_data_section(std::string_view bytes, uint64_t end) {
  DataSection data;
  EXPECT_EQ(bytes.substr(0, 8), kMagic) << "leading magic";
  data.walk = walk_records(bytes, 8, end);
  const auto& records = data.walk.records;
  if (records.empty() || records[0].opcode != kHeader || !parse_header(records[0].content)) {
    ADD_FAILURE() << "no Header right after the magic";
    return data;
  }
  data.header = *parse_header(records[0].content);
  for (std::size_t i = 1; i < records.size() && !data.data_end; ++i) {
    const Record& r = records[i];
    if (r.opcode == kChunk) {
      std::vector<Record> indexes;
      while (i + 1 < records.size() && records[i + 1].opcode == kMessageIndex) indexes.push_back(records[++i]);
      check_chunk(r, indexes, data);
      data.chunks.push_back(r);
    } else if (r.opcode == kSchema && parse_schema(r.content)) {
      remember(data.schemas, *parse_schema(r.content), "Schema");
    } else if (r.opcode == kChannel && parse_channel(r.content)) {
      remember(data.channels, *parse_channel(r.content), "Channel");
    } else if (r.opcode == kDataEnd) {
      data.data_end = i;
    } else {
      ADD_FAILURE() << "a record with opcode " << int{r.opcode} << " in the data section at " << r.offset;
    }
  }
  return data;
}

WholeFile check_whole_file(std::string_view bytes) {
  WholeFile file;
  if (bytes.size() < 16) {
    ADD_FAILURE() << "too short for two magics";
    return file;
  }
  EXPECT_EQ(bytes.substr(bytes.size() - 8), kMagic) << "trailing magic";
  file.data = check_data_section(bytes, bytes.size() - 8);
  const auto& records = file.data.walk.records;
  EXPECT_TRUE(file.data.walk.complete) << "the records do not end at the trailing magic";
  if (!file.data.data_end || records.back().opcode != kFooter || !parse_footer(records.back().content)) {
    ADD_FAILURE() << "no Data End, or no Footer as the last record";
    return file;
  }
  const Record& data_end = records[*file.data.data_end];
  EXPECT_EQ(parse_data_end(data_end.content), crc32_ieee(bytes.substr(0, data_end.offset))) << "data_section_crc";
  const Record& footer = records.back();
  file.footer = *parse_footer(footer.content);
  EXPECT_EQ(file.footer.summary_start, data_end.offset + data_end.size) << "summary_start";
  const uint64_t crc_end = footer.offset + 9 + 8 + 8;  // through summary_offset_start
  if (file.footer.summary_start <= footer.offset) {
    const std::string_view covered = bytes.substr(file.footer.summary_start, crc_end - file.footer.summary_start);
    EXPECT_EQ(file.footer.summary_crc, crc32_ieee(covered)) << "summary_crc";
  }
  check_summary({records.begin() + static_cast<std::ptrdiff_t>(*file.data.data_end) + 1, records.end() - 1}, file);
  for (const auto& [id, channel] : file.data.channels) {
    EXPECT_TRUE(file.summary_channels.count(id) && file.summary_channels.at(id) == channel) << "summary Channel " << id;
  }
  for (const auto& [id, schema] : file.data.schemas) {
    EXPECT_TRUE(file.summary_schemas.count(id) && file.summary_schemas.at(id) == schema) << "summary Schema " << id;
  }
  EXPECT_EQ(file.summary_channels.size(), file.data.channels.size()) << "summary Channels the data section lacks";
  EXPECT_EQ(file.summary_schemas.size(), file.data.schemas.size()) << "summary Schemas the data section lacks";
  check_chunk_indexes(file);
  check_statistics(file);
  return file;
}

}  // namespace actformer::recording::test
