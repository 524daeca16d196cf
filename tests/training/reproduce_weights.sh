#!/usr/bin/env bash
# ShippedWeights.AreReproducedByTheDocumentedCommand (ctest label "train",
# not in CI: it trains for real, about 15 minutes on 2 cores): the README's
# command writes weights equal to models/selector.pb byte for byte.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
BUILD="$build" "$root/scripts/train-selector" "$out/selector.pb"
if cmp "$out/selector.pb" "$root/models/selector.pb"; then
  echo "reproduced: $(sha256sum < "$out/selector.pb" | cut -c1-16) = models/selector.pb"
else
  echo "not reproduced: $(sha256sum < "$out/selector.pb" | cut -c1-16) != $(sha256sum < "$root/models/selector.pb" | cut -c1-16)" >&2
  exit 1
fi
