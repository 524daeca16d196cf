#!/usr/bin/env bash
# The docs check fails on a table naming a flag a program does not have, a
# program the build does not make, and a pass-through flag the ego lacks.
set -euo pipefail
root="$1"; build="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir -p "$work/docs/results" "$work/scripts"
cp "$root/scripts/compose" "$work/scripts/"
cp "$root/README.md" "$work/"
cat >>"$work/README.md" <<'MD'

| binary | what |
| --- | --- |
| `build/sim_harness/actformer_launch` | `--modes`, `--sweep-carz` |
| `build/sim_harness/actformer_teleport` | beams cars |
| run | `actformer_launch --ego-arg=--fusion-rangez=3` |
MD
source "$root/tests/layers/expect_problems.sh"
expect_problems \
  'README.md:[0-9]*: --sweep-carz is not a flag of actformer_launch' \
  'README.md:[0-9]*: names actformer_teleport, which the build does not make' \
  'README.md:[0-9]*: --fusion-rangez is not a flag of actformer_ego' \
  -- "$root/scripts/check-readme" "$build" "$work"
