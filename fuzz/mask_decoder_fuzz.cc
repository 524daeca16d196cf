// The request-mask decoder (both encodings) on arbitrary bytes. Input: 3
// bytes of grid size (1..2^20 cells), 1 byte of encoding, then the mask.
// Any accepted mask must give strictly ascending cells below the grid size.

#include <cstdlib>

#include "common/codec/mask_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const uint32_t num_cells = 1 + (data[0] | data[1] << 8 | (data[2] & 0x0f) << 16);
  const auto encoding = static_cast<actformer::msg::MaskEncoding>(data[3] % 3);
  const std::vector<uint8_t> mask(data + 4, data + size);
  auto cells = actformer::codec::decode_mask(encoding, mask, num_cells);
  if (!cells.is_ok()) return 0;
  for (std::size_t i = 0; i < cells->size(); ++i) {
    if ((*cells)[i] >= num_cells || (i > 0 && (*cells)[i - 1] >= (*cells)[i])) std::abort();
  }
  return 0;
}
