#pragma once
// Per-camera query masks (docs/WIRE.md): the set of active BEV cells
// of an N-cell grid, encoded as a bitset (bit q = cell q, LSB first,
// ceil(N / 8) bytes) or as run lengths (LEB128 varints alternating unset
// and set runs, starting with unset, summing to N), whichever is smaller.

#include <cstdint>
#include <vector>

#include "actformer/msg/query.h"
#include "common/core/status.h"

namespace actformer::codec {

struct EncodedMask {
  msg::MaskEncoding encoding;
  std::vector<uint8_t> data;
};

// `cells` ascending and < num_cells.
EncodedMask encode_mask(const std::vector<uint32_t>& cells, uint32_t num_cells);
std::vector<uint8_t> encode_bitset(const std::vector<uint32_t>& cells, uint32_t num_cells);
std::vector<uint8_t> encode_run_length(const std::vector<uint32_t>& cells, uint32_t num_cells);

// The ascending active cells; an error if the data does not describe
// exactly num_cells cells (wrong length, runs past the end, bad varint,
// bitset padding bits set).
Result<std::vector<uint32_t>> decode_mask(msg::MaskEncoding encoding, const std::vector<uint8_t>& data,
                                          uint32_t num_cells);

}  // namespace actformer::codec
