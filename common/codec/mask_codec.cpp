#include "common/codec/mask_codec.h"

#include <string>

namespace actformer::codec {
namespace {

void put_varint(uint64_t value, std::vector<uint8_t>& out) {
  while (value >= 0x80) {
    out.push_back(static_cast<uint8_t>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<uint8_t>(value));
}

bool get_varint(const std::vector<uint8_t>& data, std::size_t& pos, uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 64 && pos < data.size(); shift += 7) {
    const uint8_t byte = data[pos++];
    value |= static_cast<uint64_t>(byte & 0x7f) << shift;
    if (!(byte & 0x80)) return true;
  }
  return false;
}

Result<std::vector<uint32_t>> decode_bitset(const std::vector<uint8_t>& data, uint32_t num_cells) {
  const std::size_t expected = (static_cast<std::size_t>(num_cells) + 7) / 8;
  if (data.size() != expected) {
    return Status::invalid_argument("bitset mask has " + std::to_string(data.size()) + " bytes, the grid needs " +
                                    std::to_string(expected));
  }
  std::vector<uint32_t> cells;
  for (std::size_t byte = 0; byte < data.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      if (!(data[byte] >> bit & 1)) continue;
      const std::size_t cell = byte * 8 + bit;
      if (cell >= num_cells) return Status::invalid_argument("bitset mask sets padding bits past the grid");
      cells.push_back(static_cast<uint32_t>(cell));
    }
  }
  return cells;
}

Result<std::vector<uint32_t>> decode_runs(const std::vector<uint8_t>& data, uint32_t num_cells) {
  std::vector<uint32_t> cells;
  std::size_t pos = 0;
  uint64_t cell = 0;
  bool set = false;
  while (pos < data.size()) {
    uint64_t run = 0;
    if (!get_varint(data, pos, run)) return Status::invalid_argument("run-length mask has a truncated varint");
    if (run > num_cells - cell) return Status::invalid_argument("run-length mask runs past the grid");  // cell <= num_cells: no wrap
    if (set) {
      for (uint64_t i = 0; i < run; ++i) cells.push_back(static_cast<uint32_t>(cell + i));
    }
    cell += run;
    set = !set;
  }
  if (cell != num_cells) {
    return Status::invalid_argument("run-length mask covers " + std::to_string(cell) + " cells, the grid has " +
                                    std::to_string(num_cells));
  }
  return cells;
}

}  // namespace

std::vector<uint8_t> encode_bitset(const std::vector<uint32_t>& cells, uint32_t num_cells) {
  std::vector<uint8_t> bits((static_cast<std::size_t>(num_cells) + 7) / 8, 0);
  for (uint32_t cell : cells) bits[cell / 8] |= static_cast<uint8_t>(1u << (cell % 8));
  return bits;
}

std::vector<uint8_t> encode_run_length(const std::vector<uint32_t>& cells, uint32_t num_cells) {
  std::vector<uint8_t> out;
  uint32_t cursor = 0;
  std::size_t i = 0;
  while (i < cells.size()) {
    put_varint(cells[i] - cursor, out);  // unset run
    std::size_t j = i;
    while (j + 1 < cells.size() && cells[j + 1] == cells[j] + 1) ++j;
    put_varint(j - i + 1, out);  // set run
    cursor = cells[j] + 1;
    i = j + 1;
  }
  if (cursor < num_cells) put_varint(num_cells - cursor, out);
  return out;
}

EncodedMask encode_mask(const std::vector<uint32_t>& cells, uint32_t num_cells) {
  std::vector<uint8_t> runs = encode_run_length(cells, num_cells);
  std::vector<uint8_t> bits = encode_bitset(cells, num_cells);
  if (runs.size() < bits.size()) return {msg::MASK_RUN_LENGTH, std::move(runs)};
  return {msg::MASK_BITSET, std::move(bits)};
}

Result<std::vector<uint32_t>> decode_mask(msg::MaskEncoding encoding, const std::vector<uint8_t>& data,
                                          uint32_t num_cells) {
  if (encoding == msg::MASK_BITSET) return decode_bitset(data, num_cells);
  if (encoding == msg::MASK_RUN_LENGTH) return decode_runs(data, num_cells);
  return Status::invalid_argument("unknown mask encoding " + std::to_string(static_cast<int>(encoding)));
}

}  // namespace actformer::codec
