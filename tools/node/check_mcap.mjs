#!/usr/bin/env node
// Reads an MCAP recording with a reader this project did not write
// (@mcap/core) and decodes every Protobuf message with protobufjs, built
// from the FileDescriptorSet the file carries for its schema.
//
//   node tools/node/check_mcap.mjs FILE [--expect-json EXPECT.json] [--streaming]
//
// Default: McapIndexedReader (footer, summary and chunk indexes; the
// reader checks the summary CRC and each chunk's CRC, this script the
// data section CRC and the Statistics record against what it read).
// --streaming: McapStreamReader over the bytes from the start, for a file a
// killed recorder left: records are read until the data runs out, a
// missing footer is no error ("truncated": true), and only the messages of
// whole chunks are counted (a chunk is yielded once whole, its CRC checked).
// --expect-json: {"channels": {topic: {"messages": n, "schema": name}}, "min_messages": n,
// "detections": {"topic": t, "frames": [[{x, y, z, length, width, height,
// yaw}, ...], ...]}}: the last compares the cubes of t's SceneUpdates,
// message by message, with the boxes (within 1e-3); "aligned":
// {"reference": r, "topics": [t, ...]}: each t has exactly one message at
// each log time of r's messages and none at any other (one image per
// camera per frame, stamped as the reference's frame).
// Every foxglove.CompressedImage of format "jpeg" must hold a JPEG (its
// data starts with the SOI marker and ends with EOI).
//
// Prints a JSON summary on stdout. Errors: any reader exception, a message
// without a known channel or schema, a decode failure, log times going back
// within a channel, a CRC or statistics mismatch, an unmet expectation.
// Exit 0 without errors, 1 with any, 2 for bad usage.

import { open, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { crc32 } from "node:zlib";

import { readableOf } from "./mcap_readable.mjs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const require = createRequire(import.meta.url);
const protobuf = require("protobufjs");
const descriptor = require("protobufjs/ext/descriptor");

const kMaxErrorsListed = 50;
const kSampleArrayItems = 3;
const kSampleStringChars = 120;
const kReadPiece = 1 << 20;
const kCubeTolerance = 1e-3;

function usage(message) {
  process.stderr.write(`${message}\nusage: node check_mcap.mjs FILE [--expect-json EXPECT.json] [--streaming]\n`);
  process.exit(2);
}

function parseArgs(argv) {
  const args = { file: undefined, expectJson: undefined, streaming: false };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === "--streaming") args.streaming = true;
    else if (argv[i] === "--expect-json" && i + 1 < argv.length) args.expectJson = argv[++i];
    else if (!argv[i].startsWith("--") && args.file === undefined) args.file = argv[i];
    else usage(`unexpected argument: ${argv[i]}`);
  }
  if (args.file === undefined) usage("no MCAP file given");
  return args;
}

// A decoded message made short for printing: bytes as their length, long
// arrays as their first items and a count, long strings cut.
function shorten(value) {
  if (value instanceof Uint8Array) return `<${value.length} bytes>`;
  if (Array.isArray(value)) {
    const head = value.slice(0, kSampleArrayItems).map(shorten);
    return value.length > kSampleArrayItems ? [...head, `<${value.length} items>`] : head;
  }
  if (typeof value === "string" && value.length > kSampleStringChars) {
    return `${value.slice(0, kSampleStringChars)}<${value.length} chars>`;
  }
  if (value !== null && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, shorten(v)]));
  }
  return value;
}

// What the checker has seen: channels, counts, times, samples and errors.
class Tally {
  constructor(keptTopic) {
    this.keptTopic = keptTopic; // whose decoded messages are kept whole, in order
    this.kept = [];
    this.channels = {};
    this.messages = 0;
    this.firstLogTime = undefined;
    this.lastLogTime = undefined;
    this.samples = {};
    this.errors = [];
    this.errorCount = 0;
    this.decoders = new Map(); // schema id -> {type} or {error}
    this.lastTimeByChannel = new Map();
    this.timesByTopic = {}; // topic -> every log time, in reading order
  }

  error(message) {
    this.errorCount += 1;
    if (this.errors.length < kMaxErrorsListed) this.errors.push(message);
  }

  decoderFor(schema) {
    if (!this.decoders.has(schema.id)) {
      try {
        const set = descriptor.FileDescriptorSet.decode(schema.data);
        const type = protobuf.Root.fromDescriptor(set).lookupType(schema.name);
        this.decoders.set(schema.id, { type });
      } catch (e) {
        this.decoders.set(schema.id, { error: `schema ${schema.id} (${schema.name}): ${e.message}` });
        this.error(`cannot build a decoder for schema ${schema.id} (${schema.name}): ${e.message}`);
      }
    }
    return this.decoders.get(schema.id);
  }

  decode(channel, schema, data) {
    if (channel.messageEncoding === "json") return JSON.parse(new TextDecoder().decode(data));
    if (channel.messageEncoding !== "protobuf") return `<${data.length} bytes of ${channel.messageEncoding}>`;
    if (schema === undefined || schema.encoding !== "protobuf") {
      throw new Error(`no protobuf schema (schema id ${channel.schemaId})`);
    }
    const decoder = this.decoderFor(schema);
    if (decoder.error) throw new Error(`no decoder: ${decoder.error}`);
    const message = decoder.type.decode(data);
    return decoder.type.toObject(message, { longs: String, enums: String });
  }

  add(channel, schema, message) {
    if (channel === undefined) {
      this.error(`a message on unknown channel ${message.channelId}`);
      return;
    }
    const topic = channel.topic;
    this.channels[topic] ??= { schema: schema?.name ?? "", messages: 0 };
    this.channels[topic].messages += 1;
    this.messages += 1;
    const time = message.logTime;
    if (this.firstLogTime === undefined || time < this.firstLogTime) this.firstLogTime = time;
    if (this.lastLogTime === undefined || time > this.lastLogTime) this.lastLogTime = time;
    const previous = this.lastTimeByChannel.get(channel.id);
    if (previous !== undefined && time < previous) this.error(`log time goes back on ${topic}: ${time} after ${previous}`);
    this.lastTimeByChannel.set(channel.id, time);
    (this.timesByTopic[topic] ??= []).push(time);
    try {
      const decoded = this.decode(channel, schema, message.data);
      if (schema?.name === "foxglove.CompressedImage") this.checkImage(topic, time, decoded);
      if (!(topic in this.samples)) this.samples[topic] = shorten(decoded);
      if (topic === this.keptTopic) this.kept.push(decoded);
    } catch (e) {
      this.error(`message ${message.sequence} on ${topic} at ${time} does not decode: ${e.message}`);
    }
  }

  checkImage(topic, time, image) {
    if (image.format !== "jpeg") return;
    const data = image.data ?? new Uint8Array();
    const n = data.length;
    if (n < 4 || data[0] !== 0xff || data[1] !== 0xd8 || data[n - 2] !== 0xff || data[n - 1] !== 0xd9) {
      this.error(`image on ${topic} at ${time} is no JPEG (${n} bytes)`);
    }
  }

  addChannel(channel, schema) {
    this.channels[channel.topic] ??= { schema: schema?.name ?? "", messages: 0 };
  }
}

async function crcOfRange(handle, end) {
  let crc = 0;
  for (let offset = 0; offset < end; offset += kReadPiece) {
    const buffer = Buffer.alloc(Math.min(kReadPiece, end - offset));
    await handle.read(buffer, 0, buffer.length, offset);
    crc = crc32(buffer, crc);
  }
  return crc;
}

function checkStatistics(reader, tally) {
  const stats = reader.statistics;
  if (stats === undefined) {
    tally.error("no Statistics record in the summary");
    return;
  }
  if (stats.messageCount !== BigInt(tally.messages)) {
    tally.error(`Statistics message_count ${stats.messageCount}, but ${tally.messages} messages were read`);
  }
  if (stats.chunkCount !== reader.chunkIndexes.length) {
    tally.error(`Statistics chunk_count ${stats.chunkCount}, but ${reader.chunkIndexes.length} chunk indexes`);
  }
  for (const [id, count] of stats.channelMessageCounts) {
    const topic = reader.channelsById.get(id)?.topic;
    const read = tally.channels[topic]?.messages ?? 0;
    if (topic === undefined) tally.error(`Statistics count for unknown channel ${id}`);
    else if (BigInt(read) !== count) tally.error(`Statistics says ${count} messages on ${topic}, ${read} were read`);
  }
}

async function readIndexed(path, tally, summary) {
  const handle = await open(path, "r");
  try {
    const { size } = await handle.stat();
    const reader = await McapIndexedReader.Initialize({ readable: readableOf(handle, size) });
    summary.library = reader.header.library;
    summary.profile = reader.header.profile;
    summary.chunks = reader.chunkIndexes.length;
    if (reader.dataSectionCrc !== undefined) {
      const crc = await crcOfRange(handle, Number(reader.dataEndOffset));
      if (crc !== reader.dataSectionCrc) tally.error(`data_section_crc ${reader.dataSectionCrc}, computed ${crc}`);
    }
    for (const channel of reader.channelsById.values()) tally.addChannel(channel, reader.schemasById.get(channel.schemaId));
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(message.channelId);
      tally.add(channel, channel && reader.schemasById.get(channel.schemaId), message);
    }
    checkStatistics(reader, tally);
  } finally {
    await handle.close();
  }
}

// The data section and summary CRCs of a streamed file, from where its
// Data End and Footer records were found (the stream reader checks neither).
async function checkStreamedCrcs(handle, found, tally) {
  if (found.dataEnd !== undefined && found.dataEnd.record.dataSectionCrc !== 0) {
    const crc = await crcOfRange(handle, found.dataEnd.offset);
    const want = found.dataEnd.record.dataSectionCrc;
    if (crc !== want) tally.error(`data_section_crc ${want}, computed ${crc}`);
  }
  if (found.footer !== undefined && found.footer.record.summaryCrc !== 0) {
    const start = Number(found.footer.record.summaryStart);
    const end = found.footer.offset + 9 + 8 + 8; // through summary_offset_start
    const buffer = Buffer.alloc(Math.max(0, end - start));
    await handle.read(buffer, 0, buffer.length, start);
    const crc = crc32(buffer);
    if (crc !== found.footer.record.summaryCrc) tally.error(`summary_crc ${found.footer.record.summaryCrc}, computed ${crc}`);
  }
  if (found.statistics !== undefined && found.statistics.messageCount !== BigInt(tally.messages)) {
    tally.error(`Statistics message_count ${found.statistics.messageCount}, but ${tally.messages} messages were read`);
  }
}

async function readStreaming(path, tally, summary) {
  const reader = new McapStreamReader({ validateCrcs: true, includeChunks: true });
  const schemas = new Map();
  const channels = new Map();
  const found = {}; // dataEnd, footer: {record, offset}; statistics
  let appended = 0;
  const offsetOf = (recordSize) => appended - reader.bytesRemaining() - recordSize;
  summary.chunks = 0;
  const handle = await open(path, "r");
  try {
    const buffer = Buffer.alloc(kReadPiece);
    for (;;) {
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, appended);
      if (bytesRead === 0) break;
      reader.append(new Uint8Array(buffer.buffer, buffer.byteOffset, bytesRead).slice());
      appended += bytesRead;
      for (let record; (record = reader.nextRecord()); ) {
        if (record.type === "Header") Object.assign(summary, { library: record.library, profile: record.profile });
        else if (record.type === "Schema") schemas.set(record.id, record);
        else if (record.type === "Channel") {
          channels.set(record.id, record);
          tally.addChannel(record, schemas.get(record.schemaId));
        } else if (record.type === "Message") {
          const channel = channels.get(record.channelId);
          tally.add(channel, channel && schemas.get(channel.schemaId), record);
        } else if (record.type === "Chunk") summary.chunks += 1;
        else if (record.type === "Statistics") found.statistics = record;
        else if (record.type === "DataEnd") found.dataEnd = { record, offset: offsetOf(9 + 4) };
        // The reader hands the Footer over once it has read the trailing magic too.
        else if (record.type === "Footer") found.footer = { record, offset: offsetOf(9 + 20 + 8) };
      }
    }
    summary.truncated = !reader.done();
    summary.bytes_after_last_whole_record = reader.bytesRemaining();
    await checkStreamedCrcs(handle, found, tally);
  } finally {
    await handle.close();
  }
}

function cubesOf(scene) {
  const cubes = (scene.entities ?? []).flatMap((entity) => entity.cubes ?? []);
  return cubes.map(({ pose = {}, size = {} }) => ({
    x: pose.position?.x ?? 0,
    y: pose.position?.y ?? 0,
    z: pose.position?.z ?? 0,
    length: size.x ?? 0,
    width: size.y ?? 0,
    height: size.z ?? 0,
    yaw: 2 * Math.atan2(pose.orientation?.z ?? 0, pose.orientation?.w ?? 1),
  }));
}

function cubeMismatch(cube, box) {
  for (const key of ["x", "y", "z", "length", "width", "height"]) {
    if (!(Math.abs(cube[key] - box[key]) <= kCubeTolerance)) return `${key} ${cube[key]} vs ${box[key]}`;
  }
  const turn = Math.abs(Math.atan2(Math.sin(cube.yaw - box.yaw), Math.cos(cube.yaw - box.yaw)));
  return turn <= kCubeTolerance ? undefined : `yaw ${cube.yaw} vs ${box.yaw}`;
}

function checkDetections({ topic, frames }, tally) {
  if (tally.kept.length !== frames.length) {
    tally.error(`expected: ${frames.length} detection frames on ${topic}, the file has ${tally.kept.length}`);
  }
  for (let i = 0; i < Math.min(frames.length, tally.kept.length); ++i) {
    const cubes = cubesOf(tally.kept[i]);
    if (cubes.length !== frames[i].length) {
      tally.error(`expected: ${frames[i].length} cubes in frame ${i} of ${topic}, the file has ${cubes.length}`);
      continue;
    }
    cubes.forEach((cube, j) => {
      const mismatch = cubeMismatch(cube, frames[i][j]);
      if (mismatch) tally.error(`expected: frame ${i} of ${topic}, cube ${j}: ${mismatch}`);
    });
  }
}

// Each topic: one message at each of the reference's log times, no other.
function checkAligned({ reference, topics }, tally, summary) {
  const want = tally.timesByTopic[reference] ?? [];
  if (want.length === 0) tally.error(`expected: messages on ${reference}, the alignment reference`);
  const key = (times) => [...times].sort((a, b) => (a < b ? -1 : a > b ? 1 : 0)).join(",");
  summary.aligned = { reference, frames: want.length, topics: {} };
  for (const topic of topics ?? []) {
    const got = tally.timesByTopic[topic] ?? [];
    const same = key(got) === key(want);
    summary.aligned.topics[topic] = same;
    if (!same) tally.error(`expected: ${topic} to have exactly one message at each of the ${want.length} log times of ${reference}; its ${got.length} are not that`);
  }
}

function checkExpectations(expect, tally, summary) {
  for (const [topic, want] of Object.entries(expect.channels ?? {})) {
    const got = summary.channels[topic];
    if (got === undefined) tally.error(`expected: channel ${topic}, which the file does not have`);
    else {
      if (want.messages !== undefined && got.messages !== want.messages) {
        tally.error(`expected: ${want.messages} messages on ${topic}, the file has ${got.messages}`);
      }
      if (want.schema !== undefined && got.schema !== want.schema) tally.error(`expected: ${topic} in ${want.schema}, the file has ${got.schema}`);
    }
  }
  if (expect.min_messages !== undefined && summary.messages < expect.min_messages) {
    tally.error(`expected: at least ${expect.min_messages} messages, the file has ${summary.messages}`);
  }
  if (expect.detections !== undefined) checkDetections(expect.detections, tally);
  if (expect.aligned !== undefined) checkAligned(expect.aligned, tally, summary);
  const known = new Set(["channels", "min_messages", "detections", "aligned"]);
  for (const key of Object.keys(expect)) if (!known.has(key)) tally.error(`expected: unknown expectation "${key}"`);
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  let expect;
  try {
    expect = args.expectJson === undefined ? undefined : JSON.parse(await readFile(args.expectJson, "utf8"));
  } catch (e) {
    usage(`cannot read expectations ${args.expectJson}: ${e.message}`);
  }
  const tally = new Tally(expect?.detections?.topic);
  const summary = { file: args.file, mode: args.streaming ? "streaming" : "indexed" };
  try {
    await (args.streaming ? readStreaming : readIndexed)(args.file, tally, summary);
  } catch (e) {
    tally.error(`reader: ${e.message}`);
  }
  Object.assign(summary, {
    channels: tally.channels,
    messages: tally.messages,
    first_log_time: tally.firstLogTime?.toString() ?? null,
    last_log_time: tally.lastLogTime?.toString() ?? null,
    decoded_samples: tally.samples,
  });
  if (expect !== undefined) checkExpectations(expect, tally, summary);
  summary.error_count = tally.errorCount;
  summary.errors = tally.errors;
  process.stdout.write(`${JSON.stringify(summary, null, 2)}\n`);
  if (tally.errorCount > 0) {
    process.stderr.write(`check_mcap: ${tally.errorCount} error(s) in ${args.file}; first: ${tally.errors[0]}\n`);
    process.exit(1);
  }
}

await main();
