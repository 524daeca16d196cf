#pragma once
// The C allocator tuned for processes that allocate their frame buffers
// anew every frame (rendered images, depth and instance maps, feature maps:
// hundreds of kB each). By default glibc serves such blocks with mmap, or
// trims the heap when they are freed, so each frame faults its pages in
// again; how often depends on how long other code holds a frame (a recorder
// keeping the images made the render step 20 -> 35 ms). Tuned, blocks below
// 64 MB come from the heap and up to 256 MB of freed heap is kept for the
// next frame: a bounded amount of memory traded for no page faults.
// Call first thing in main(); idempotent.

namespace actformer {

void keep_frame_buffers_in_heap();

}  // namespace actformer
