#!/usr/bin/env bash
# The node libraries' unit tests (and the shared layers') link without Fast
# DDS: ldd of each test binary names no libfastrtps. The DDS tests do, which
# shows the check can see it.
set -euo pipefail
build="$1"
for binary in actformer_common_tests actformer_agent_tests actformer_ego_tests; do
  if ldd "$build/tests/$binary" | grep fastrtps; then
    echo "$binary links Fast DDS"; exit 1
  fi
  echo "$binary: no libfastrtps"
done
# grep reads all of ldd's output (grep -q would stop early and, under pipefail, fail the pipeline on ldd's SIGPIPE)
ldd "$build/tests/actformer_dds_tests" | grep libfastrtps >/dev/null
echo "actformer_dds_tests: links libfastrtps, as it should"
