#!/usr/bin/env bash
# Foxglove's own client (tools/node/check_foxglove_ws.mjs on
# @foxglove/ws-protocol) against our live server
# (tests/recording/serve_sample_channels.cpp): both sample topics arrive and
# decode with the advertised schema; a topic never advertised, too few
# messages in time and a server that is not there all fail.
#   node_foxglove_ws_checker_test.sh SERVE_SAMPLE_CHANNELS
set -uo pipefail
serve="$1"
checker="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../tools/node" && pwd)/check_foxglove_ws.mjs"
dir="$(mktemp -d)"
server_pid=""
trap '[[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null; rm -rf "$dir"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/expect_exit.sh"
"$serve" --seconds 60 >"$dir/port" 2>"$dir/serve.err" &
server_pid=$!
for _ in $(seq 100); do [[ -s "$dir/port" ]] && break; sleep 0.1; done
port="$(head -n1 "$dir/port")"
[[ "$port" =~ ^[0-9]+$ ]] || { echo "FAIL: the server printed no port"; cat "$dir/serve.err"; exit 1; }
url="ws://127.0.0.1:$port"

expect 0 "both topics, decoded" -- node "$checker" --url "$url" --expect-topics /sample/a,/sample/b --min-messages 10 --timeout-s 30 --decode
grep -q '"decodeErrors": 0' "$dir/out.json" || { echo "FAIL: no decode count in the summary"; failures=$((failures + 1)); }
expect 1 "a topic never advertised" -- node "$checker" --url "$url" --expect-topics /sample/a,/missing --timeout-s 2
grep -q '/missing' "$dir/err.txt" || { echo "FAIL: the missing topic is not named"; failures=$((failures + 1)); }
expect 1 "too few messages in time" -- node "$checker" --url "$url" --expect-topics /sample/a --min-messages 100000 --timeout-s 2
kill "$server_pid"; wait "$server_pid" 2>/dev/null; server_pid=""
expect 1 "no server" -- node "$checker" --url "$url" --expect-topics /sample/a --timeout-s 5
echo "$passes passed, $failures failed"
exit $((failures > 0))
