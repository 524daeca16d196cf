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
ldd "$build/tests/actformer_dds_tests" | grep -q libfastrtps
echo "actformer_dds_tests: links libfastrtps, as it should"
