// An @mcap/core IReadable over an open file (fs/promises FileHandle), for
// McapIndexedReader; a short read is an error. Shared by check_mcap.mjs and
// dump_frame.mjs.
export function readableOf(handle, size) {
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = Buffer.alloc(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) throw new Error(`short read: ${bytesRead} of ${length} bytes at ${offset}`);
      return new Uint8Array(buffer.buffer, buffer.byteOffset, bytesRead);
    },
  };
}
