// Checks a live Foxglove WebSocket server (foxglove.websocket.v1) with the
// client Foxglove publishes (@foxglove/ws-protocol's FoxgloveClient over a
// `ws` WebSocket): subscribes to every channel advertised, counts the
// messages of each topic and exits 0 once every expected topic has at
// least N of them, printing a JSON summary of the counts. Exits 1 with a
// message when the time is up first (naming the topics never advertised,
// or short of messages) or, with --decode, when a message does not decode
// with the schema its channel advertised. A connection that fails or
// closes is tried again every half second until the time is up (a run's
// server may not be listening yet), the counts going on.
//
//   node tools/node/check_foxglove_ws.mjs --url ws://127.0.0.1:PORT \
//     --expect-topics /a,/b [--min-messages N] [--timeout-s 60] [--decode]
//
// --decode builds each protobuf channel's type with protobufjs from the
// advertised schema (a base64 FileDescriptorSet) and decodes every message.
import { parseArgs } from "node:util";
import foxglove from "@foxglove/ws-protocol";
import WebSocket from "ws";
import protobuf from "protobufjs";
import "protobufjs/ext/descriptor.js"; // adds Root.fromDescriptor

const { FoxgloveClient } = foxglove;

function usage(problem) {
  console.error(`check_foxglove_ws: ${problem}`);
  console.error(
    "usage: check_foxglove_ws.mjs --url ws://HOST:PORT --expect-topics a,b,c [--min-messages N] [--timeout-s S] [--decode]",
  );
  process.exit(2);
}

function readOptions() {
  let values;
  try {
    ({ values } = parseArgs({
      options: {
        url: { type: "string" },
        "expect-topics": { type: "string" },
        "min-messages": { type: "string", default: "1" },
        "timeout-s": { type: "string", default: "60" },
        decode: { type: "boolean", default: false },
      },
    }));
  } catch (error) {
    usage(error.message);
  }
  if (!values.url) usage("--url is required");
  const topics = (values["expect-topics"] ?? "").split(",").filter((t) => t.length > 0);
  if (topics.length === 0) usage("--expect-topics needs at least one topic");
  const minMessages = Number(values["min-messages"]);
  const timeoutS = Number(values["timeout-s"]);
  if (!Number.isInteger(minMessages) || minMessages < 1) usage("--min-messages must be a whole number >= 1");
  if (!(timeoutS > 0)) usage("--timeout-s must be a positive number");
  return { url: values.url, topics, minMessages, timeoutS, decode: values.decode };
}

// The protobufjs type of a channel, or throws why there is none.
function protobufType(channel) {
  if (channel.encoding !== "protobuf") throw new Error(`encoding ${channel.encoding} is not protobuf`);
  const root = protobuf.Root.fromDescriptor(Buffer.from(channel.schema, "base64"));
  return root.lookupType(channel.schemaName);
}

const options = readOptions();
const topics = new Map(); // topic -> { channelId, messages, decodeErrors, lastLogTimeNs, problem }
const statuses = [];
let serverName = null;
let finished = false;
let client = null; // the current connection's
let lastProblem = null; // why the last connection failed or closed

function summary(ok, message) {
  const counts = {};
  for (const [topic, t] of topics) {
    counts[topic] = { messages: t.messages, lastLogTimeNs: t.lastLogTimeNs };
    if (options.decode) counts[topic].decodeErrors = t.decodeErrors;
    if (t.problem) counts[topic].problem = t.problem;
  }
  const missing = options.topics.filter((t) => !topics.has(t));
  return { ok, message, url: options.url, server: serverName, minMessages: options.minMessages, topics: counts, missing, statuses, lastProblem };
}

function finish(ok, message) {
  if (finished) return;
  finished = true;
  console.log(JSON.stringify(summary(ok, message), null, 2));
  if (!ok) console.error(`check_foxglove_ws: FAILED: ${message}`);
  client?.close();
  process.exit(ok ? 0 : 1);
}

function decodeFailures() {
  return options.topics.filter((t) => topics.get(t)?.decodeErrors > 0 || topics.get(t)?.problem);
}

function checkDone() {
  const short = options.topics.filter((t) => (topics.get(t)?.messages ?? 0) < options.minMessages);
  if (short.length > 0) return;
  const failures = decodeFailures();
  if (failures.length > 0) finish(false, `messages on ${failures.join(", ")} did not decode with their schema`);
  else finish(true, `every expected topic has at least ${options.minMessages} message(s)`);
}

// One connection; when it fails or closes before the check is done, the
// next one is tried shortly (a run's server may not be up yet, or may come
// back), counting on from where this one left off.
function connect() {
  let ws;
  try {
    ws = new WebSocket(options.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  } catch (error) {
    usage(`--url ${options.url}: ${error.message}`);
  }
  const current = new FoxgloveClient({ ws });
  const bySubscription = new Map(); // subscription id -> { topic, type }
  let over = false;
  const retry = (problem) => {
    if (over || finished) return;
    over = true;
    lastProblem = problem;
    setTimeout(connect, 500);
  };
  client = current;
  current.on("serverInfo", (info) => {
    serverName = info.name;
  });
  current.on("status", (status) => {
    statuses.push({ level: status.level, message: status.message });
    console.error(`check_foxglove_ws: server status (level ${status.level}): ${status.message}`);
  });
  current.on("advertise", (channels) => {
    for (const channel of channels) {
      const entry = topics.get(channel.topic) ?? { messages: 0, decodeErrors: 0, lastLogTimeNs: null, problem: null };
      entry.channelId = channel.id;
      let type = null;
      if (options.decode) {
        try {
          type = protobufType(channel);
        } catch (error) {
          entry.problem = `schema ${channel.schemaName}: ${error.message}`;
        }
      }
      topics.set(channel.topic, entry);
      bySubscription.set(current.subscribe(channel.id), { topic: channel.topic, type });
    }
  });
  current.on("message", ({ subscriptionId, timestamp, data }) => {
    const sub = bySubscription.get(subscriptionId);
    if (!sub) return;
    const entry = topics.get(sub.topic);
    entry.messages += 1;
    entry.lastLogTimeNs = timestamp.toString();
    if (sub.type) {
      try {
        sub.type.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      } catch {
        entry.decodeErrors += 1;
      }
    }
    checkDone();
  });
  current.on("error", (error) => retry(`connection error: ${error.message}`));
  current.on("close", (event) => retry(`the server closed the connection (code ${event.code})`));
}

connect();

setTimeout(() => {
  const missing = options.topics.filter((t) => !topics.has(t));
  const why = lastProblem ? ` (last connection problem: ${lastProblem})` : "";
  if (missing.length > 0) {
    finish(false, `expected topic(s) never advertised within ${options.timeoutS} s: ${missing.join(", ")}${why}`);
    return;
  }
  const short = options.topics
    .filter((t) => topics.get(t).messages < options.minMessages)
    .map((t) => `${t} has ${topics.get(t).messages}`);
  finish(false, `timed out after ${options.timeoutS} s waiting for ${options.minMessages} message(s): ${short.join(", ")}${why}`);
}, options.timeoutS * 1000);
