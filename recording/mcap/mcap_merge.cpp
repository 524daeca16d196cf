#include "recording/mcap/mcap_merge.h"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "recording/mcap/mcap_reader.h"

namespace actformer::recording {
namespace {

struct Input {
  std::unique_ptr<McapReader> reader;
  std::optional<McapMessage> head;  // its next message, if any
  std::map<uint16_t, uint16_t> out_ids;  // its channel id -> the output's
};

bool same_channel(const Channel& a, const Channel& b) {
  return a.topic == b.topic && a.message_encoding == b.message_encoding && a.schema.name == b.schema.name &&
         a.schema.encoding == b.schema.encoding && a.schema.data == b.schema.data;
}

class Merge {
 public:
  Merge(std::vector<Input> inputs, std::unique_ptr<McapWriter> writer) : inputs_(std::move(inputs)), writer_(std::move(writer)) {}

  Status run(McapMergeResult& result) {
    for (Input& in : inputs_) {
      if (Status s = advance(in); !s.is_ok()) return s;
    }
    for (;;) {
      Input* first = nullptr;
      for (Input& in : inputs_) {
        if (in.head && (first == nullptr || in.head->log_time < first->head->log_time)) first = &in;
      }
      if (first == nullptr) break;
      auto id = out_channel(*first, first->head->channel_id);
      if (!id.is_ok()) return id.status();
      if (Status s = writer_->write(*id, first->head->log_time, first->head->data); !s.is_ok()) return s;
      ++result.messages;
      if (Status s = advance(*first); !s.is_ok()) return s;
    }
    for (Input& in : inputs_) {  // channels that never had a message
      for (const auto& [id, channel] : in.reader->channels()) {
        if (auto out = out_channel(in, id); !out.is_ok()) return out.status();
      }
      if (in.reader->truncated()) result.truncated.push_back(in.reader->path());
    }
    result.channels = topics_.size();
    return writer_->close();
  }

 private:
  static Status advance(Input& in) {
    auto next = in.reader->next();
    if (!next.is_ok()) return next.status();
    in.head = std::move(next).value();
    return Status::ok();
  }

  Result<uint16_t> out_channel(Input& in, uint16_t id) {
    if (const auto known = in.out_ids.find(id); known != in.out_ids.end()) return known->second;
    const Channel& channel = in.reader->channels().at(id);
    uint16_t out = 0;
    if (const auto topic = topics_.find(channel.topic); topic != topics_.end()) {
      if (!same_channel(topic->second.first, channel)) {
        return Status::invalid_argument("cannot merge " + in.reader->path() + ": topic " + channel.topic +
                                        " has another encoding or schema in an earlier input");
      }
      out = topic->second.second;
    } else {
      auto added = writer_->add_channel(channel);
      if (!added.is_ok()) return added.status();
      out = *added;
      topics_.emplace(channel.topic, std::pair{channel, out});
    }
    in.out_ids.emplace(id, out);
    return out;
  }

  std::vector<Input> inputs_;
  std::unique_ptr<McapWriter> writer_;
  std::map<std::string, std::pair<Channel, uint16_t>> topics_;  // topic -> its channel and output id
};

}  // namespace

Result<McapMergeResult> merge_mcap_files(const std::vector<std::string>& inputs, const std::string& output, McapWriterOptions options) {
  if (inputs.empty()) return Status::invalid_argument("no MCAP files to merge into " + output);
  std::vector<Input> readers;
  for (const std::string& path : inputs) {
    auto reader = McapReader::open(path);
    if (!reader.is_ok()) return reader.status();
    readers.push_back({std::move(reader).value(), std::nullopt, {}});
  }
  const std::string part = output + ".part";
  auto writer = McapWriter::open(part, std::move(options));
  if (!writer.is_ok()) return writer.status();
  McapMergeResult result;
  result.inputs = inputs.size();
  Status merged = Merge(std::move(readers), std::move(writer).value()).run(result);
  std::error_code error;
  if (merged.is_ok()) {
    std::filesystem::rename(part, output, error);
    if (error) merged = Status::io("cannot rename " + part + " to " + output + ": " + error.message());
  }
  if (!merged.is_ok()) {
    std::filesystem::remove(part, error);
    return merged;
  }
  result.bytes = std::filesystem::file_size(output, error);
  return result;
}

}  // namespace actformer::recording
