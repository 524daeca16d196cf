// A viewer that subscribes to every channel of a live Foxglove WebSocket
// server and then stops reading (its TCP socket paused), until it is
// killed: what a frozen or far-away viewer looks like to the server. Used by
// bench/recording_overhead.py. Keeps retrying the connection until it
// succeeds or --timeout-s passes.
//
//   node tools/node/stalled_viewer.mjs --url ws://127.0.0.1:PORT [--stall-after-s 1] [--timeout-s 120]
import { parseArgs } from "node:util";
import foxglove from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = foxglove;
const { values } = parseArgs({
  options: {
    url: { type: "string" },
    "stall-after-s": { type: "string", default: "1" },
    "timeout-s": { type: "string", default: "120" },
  },
});
if (!values.url) {
  console.error("usage: stalled_viewer.mjs --url ws://HOST:PORT [--stall-after-s S] [--timeout-s S]");
  process.exit(2);
}
const deadline = Date.now() + Number(values["timeout-s"]) * 1000;

function connect() {
  const ws = new WebSocket(values.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  let stalled = false;
  client.on("advertise", (channels) => {
    for (const channel of channels) client.subscribe(channel.id);
    if (!stalled) {
      stalled = true;
      setTimeout(() => {
        ws._socket.pause();
        console.log(JSON.stringify({ stalled: true, url: values.url }));
      }, Number(values["stall-after-s"]) * 1000);
    }
  });
  client.on("error", () => {});
  client.on("close", () => {
    if (!stalled && Date.now() < deadline) setTimeout(connect, 250);
  });
}
connect();
setInterval(() => {}, 1 << 30);
