#!/usr/bin/env bash
# ShippedBackbone.IsReproducedByTheDocumentedCommand (ctest label "train",
# not in CI: it trains for real, about 20 minutes on 2 cores):
# scripts/train-backbone writes models/backbone.onnx and models/backbone.pbtxt
# byte for byte.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
BUILD="$build" "$root/scripts/train-backbone" "$out"
status=0
for f in backbone.onnx backbone.pbtxt; do
  if cmp "$out/$f" "$root/models/$f"; then
    echo "reproduced: $(sha256sum < "$out/$f" | cut -c1-16) = models/$f"
  else
    echo "not reproduced: $(sha256sum < "$out/$f" | cut -c1-16) != $(sha256sum < "$root/models/$f" | cut -c1-16) (models/$f)" >&2
    status=1
  fi
done
exit $status
