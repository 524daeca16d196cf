#include "common/core/frame_allocator.h"

#include <malloc.h>

namespace actformer {

void keep_frame_buffers_in_heap() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace actformer
