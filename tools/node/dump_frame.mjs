// Dumps what a viewer would show of one frame of a run.mcap, read with
// @mcap/core and decoded with each channel's own schema (protobufjs), into
// a folder for bench/plot_recording.py: every camera image of the frame
// (<topic>.jpg), the grids (grids.json: cells, rows, columns), the boxes
// (boxes.json: detections and ground truth) and, over the whole file, the
// per-partner bytes received and the stage times (series.json).
//
//   node tools/node/dump_frame.mjs run.mcap --frame 10 --out DIR
import { mkdir, open, writeFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { parseArgs } from "node:util";
import path from "node:path";
import { readableOf } from "./mcap_readable.mjs";
import { McapIndexedReader } from "@mcap/core";
import protobuf from "protobufjs";

const require = createRequire(import.meta.url);
const descriptor = require("protobufjs/ext/descriptor");

const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: { frame: { type: "string", default: "0" }, out: { type: "string" } },
});
if (positionals.length !== 1 || !values.out) {
  console.error("usage: dump_frame.mjs FILE.mcap --frame N --out DIR");
  process.exit(2);
}
const wanted = Number(values.frame);

const types = new Map();
function typeOf(schema) {
  if (!types.has(schema.id)) {
    const set = descriptor.FileDescriptorSet.decode(schema.data);
    types.set(schema.id, protobuf.Root.fromDescriptor(set).lookupType(schema.name));
  }
  return types.get(schema.id);
}

const handle = await open(positionals[0], "r");
const { size } = await handle.stat();
const reader = await McapIndexedReader.Initialize({ readable: readableOf(handle, size) });
await mkdir(values.out, { recursive: true });

// The log times of the frames, in order, from the stats channel.
const frames = [];
const series = { frame: [], total_ms: [], bytes_received: {} };
const decoded = [];
for await (const message of reader.readMessages()) {
  const channel = reader.channelsById.get(message.channelId);
  const type = typeOf(reader.schemasById.get(channel.schemaId));
  const value = type.toObject(type.decode(message.data), { longs: Number, bytes: Buffer, defaults: true });
  decoded.push({ topic: channel.topic, logTime: message.logTime, value });
  if (channel.topic.endsWith("/stats")) {
    frames.push(message.logTime);
    series.frame.push(value.frame_id);
    series.total_ms.push(value.stages.total_ms);
    for (const p of value.partners) {
      (series.bytes_received[`agent_${p.agent_id}`] ??= []).push(p.bytes_received);
    }
  }
}
await handle.close();
if (wanted >= frames.length) {
  console.error(`dump_frame: the file has ${frames.length} frames`);
  process.exit(1);
}
const at = frames[wanted];
const grids = {};
const boxes = {};
for (const { topic, logTime, value } of decoded) {
  if (logTime !== at) continue;
  const leaf = topic.replace(/^\/ego_\d+\//, "").replace(/\//g, "_");
  if (value.format === "jpeg") await writeFile(path.join(values.out, `${leaf}.jpg`), Buffer.from(value.data));
  if (value.column_count !== undefined && value.cell_stride !== undefined) {
    const data = Buffer.from(value.data);
    const cells = [];
    for (let i = 0; i + 4 <= data.length; i += value.cell_stride) cells.push(data.readFloatLE(i));
    grids[leaf] = { columns: value.column_count, rows: cells.length / value.column_count, cells,
                    origin: [value.pose.position.x, value.pose.position.y], cell: [value.cell_size.x, value.cell_size.y] };
  }
  if (value.entities !== undefined) {
    boxes[leaf] = value.entities.flatMap((e) => e.cubes.map((c) => ({
      x: c.pose.position.x, y: c.pose.position.y, length: c.size.x, width: c.size.y,
      yaw: 2 * Math.atan2(c.pose.orientation.z, c.pose.orientation.w), alpha: c.color.a, green: c.color.g })));
  }
}
await writeFile(path.join(values.out, "grids.json"), JSON.stringify(grids));
await writeFile(path.join(values.out, "boxes.json"), JSON.stringify(boxes));
await writeFile(path.join(values.out, "series.json"), JSON.stringify(series));
console.log(JSON.stringify({ frames: frames.length, frame: wanted, grids: Object.keys(grids), boxes: Object.keys(boxes) }));
