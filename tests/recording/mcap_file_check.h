#pragma once
// GoogleTest checks of MCAP bytes against the specification, built on the
// test's own reader (mcap_file_walk.h). Each reports every rule broken as a
// non-fatal failure naming the rule, and returns what it read.

#include <cstddef>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "tests/recording/mcap_file_walk.h"

namespace actformer::recording::test {

// The data section as far as it goes: magic, Header, then Chunks each
// followed by a Message Index per channel with messages in it (offsets and
// log times checked against the chunk's records, the chunk's CRC, sizes
// and time range too), bare Schema/Channel records, up to Data End.
struct DataSection {
  HeaderRecord header;
  RecordWalk walk;                     // the top-level records from offset 8
  std::vector<Record> chunks;          // the Chunk records
  std::vector<MessageRecord> messages;  // from every chunk, in file order
  std::map<uint16_t, ChannelRecord> channels;  // every Channel record seen
  std::map<uint16_t, SchemaRecord> schemas;    // every Schema record seen
  std::optional<std::size_t> data_end;  // its index in walk.records
};

// For a file cut anywhere (a killed writer): the records that are whole.
DataSection check_data_section(std::string_view bytes, uint64_t end);

// A closed file: its data section, the Data End CRC, the summary (grouped
// Schemas, Channels, Statistics, Chunk Indexes, each checked against the
// data section), the Summary Offsets, the Footer and both magics.
struct WholeFile {
  DataSection data;
  std::map<uint16_t, SchemaRecord> summary_schemas;
  std::map<uint16_t, ChannelRecord> summary_channels;
  std::optional<StatisticsRecord> statistics;
  std::vector<ChunkIndexRecord> chunk_indexes;
  std::vector<SummaryOffsetRecord> summary_offsets;
  FooterRecord footer;
};
WholeFile check_whole_file(std::string_view bytes);

}  // namespace actformer::recording::test
