#!/usr/bin/env bash
# The independent MCAP reader (tools/node/check_mcap.mjs on @mcap/core) on
# files our writer made (tests/recording/write_sample_mcap.cpp): a good file
# passes indexed and streaming; a file whose writer was killed before close
# fails indexed but reads streaming up to its last complete chunk; a byte
# flipped inside a chunk, or a message that does not decode with its
# schema, fails both ways; so do expectations the file does not meet
# (a count, channels not at the same log times).
#   node_mcap_checker_test.sh WRITE_SAMPLE_MCAP
set -uo pipefail
writer="$1"
checker="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../tools/node" && pwd)/check_mcap.mjs"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/expect_exit.sh"
"$writer" "$dir/good.mcap" --messages 400 --chunk-size 8192 || exit 1
"$writer" "$dir/killed.mcap" --messages 403 --chunk-size 8192 --kill-before-close 2>/dev/null
"$writer" "$dir/bad.mcap" --messages 50 --bad-message || exit 1
cp "$dir/good.mcap" "$dir/flipped.mcap"
printf '\xff' | dd of="$dir/flipped.mcap" bs=1 seek=5000 conv=notrunc status=none

expect 0 "good, indexed" -- node "$checker" "$dir/good.mcap"
grep -Eq '"messages": ?400' "$dir/out.json" || { echo "FAIL: good: not 400 messages"; failures=$((failures + 1)); }
expect 0 "good, streaming" -- node "$checker" "$dir/good.mcap" --streaming
expect 1 "killed, indexed (no footer)" -- node "$checker" "$dir/killed.mcap"
expect 0 "killed, streaming" -- node "$checker" "$dir/killed.mcap" --streaming
grep -Eq '"truncated": ?true' "$dir/out.json" || { echo "FAIL: killed: not reported truncated"; failures=$((failures + 1)); }
expect 1 "flipped byte, indexed" -- node "$checker" "$dir/flipped.mcap"
expect 1 "flipped byte, streaming" -- node "$checker" "$dir/flipped.mcap" --streaming
expect 1 "undecodable message" -- node "$checker" "$dir/bad.mcap"
echo "{\"channels\": {\"/clock/a\": {\"messages\": 101}}}" > "$dir/expect.json"
expect 1 "wrong expectation" -- node "$checker" "$dir/good.mcap" --expect-json "$dir/expect.json"
echo '{"aligned": {"reference": "/clock/a", "topics": ["/clock/a"]}}' > "$dir/aligned.json"
expect 0 "aligned with itself" -- node "$checker" "$dir/good.mcap" --expect-json "$dir/aligned.json"
echo '{"aligned": {"reference": "/clock/a", "topics": ["/clock/b"]}}' > "$dir/misaligned.json"
expect 1 "channels at other log times" -- node "$checker" "$dir/good.mcap" --expect-json "$dir/misaligned.json"
exit $((failures > 0))
