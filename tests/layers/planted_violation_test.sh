#!/usr/bin/env bash
# The layering check fails on a planted violation, and says which file and
# which rule: a copy of the sources where the ego node includes the DDS bus
# and the agent includes a Fast DDS header, and where the table forgets a
# dependency.
set -euo pipefail
root="$1"; build="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cp -r "$root/common" "$root/agent" "$root/ego" "$root/sim_harness" "$root/training" "$root/docs" "$work/"
echo '#include "common/pubsub/dds/dds_bus.h"' >>"$work/ego/pose_table.cpp"
echo '#include <fastdds/dds/core/Entity.hpp>' >>"$work/agent/request_server.h"
sed -i 's/^| `actformer_sampling` | `common\/sampling` | `geometry` |/| `actformer_sampling` | `common\/sampling` | `core` |/' "$work/docs/ARCHITECTURE.md"
source "$root/tests/layers/expect_problems.sh"
expect_problems \
  'ego/pose_table.cpp:[0-9]*: includes common/pubsub/dds/dds_bus.h (actformer_pubsub_dds), which actformer_ego may not use' \
  'agent/request_server.h:[0-9]*: includes <fastdds/dds/core/Entity.hpp> (fastrtps), which actformer_agent may not use' \
  'docs/ARCHITECTURE.md: actformer_sampling may use geometry in the build, core in the table' \
  -- "$root/scripts/check-layers" "$build" "$work"
