#!/usr/bin/env bash
# The compose scenarios for real: every scenario file is valid compose
# (docker-compose config), then scripts/compose builds the image and runs
# `intersection` (5 cars, active, 10 lockstep frames) with every process a
# container of its own, and its summary must match a localhost run of the
# same scenario and seed: every partner answers every frame, AP and bytes
# per frame agree. Then `secure` (the same under DDS-Security, certificates
# made for the run) on the same image must agree as well, every container
# authenticated. Then `all-egos` (3 vehicles, each an ego and an agent in
# one container) must fuse both partners in every frame at every ego. Uses only the compose network it creates (10.79.0.0/24)
# and loopback; removes its containers, network and image tag, and the
# engine if it started one, also on failure.
#   compose_test.sh BUILD_DIR     exit 0 pass, 1 fail, 77 skipped (no engine can run here)
set -euo pipefail
ACTFORMER_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "$1" && pwd)"
source "$ACTFORMER_ROOT/scripts/lib/docker.sh"
work="$(mktemp -d /tmp/actformer-compose-test.XXXXXX)"
tag="actformer-dds:ci-$$"
frames=10

cleanup() {
  local code=$?
  docker rmi "$tag" >/dev/null 2>&1 || true
  docker_engine_down
  if [[ $code -eq 0 || $code -eq 77 ]]; then rm -rf "$work"; else echo "compose test: kept $work"; fi
  exit "$code"
}
trap cleanup EXIT

echo "== every scenario is valid compose"
for file in "$ACTFORMER_ROOT"/docker/*.yml; do
  [[ "$(basename "$file")" == compose.yml ]] && continue
  ACTFORMER_RESULTS="$work" docker-compose -f "$ACTFORMER_ROOT/docker/compose.yml" -f "$file" config -q
  echo "$(basename "$file" .yml): ok"
done

if ! docker_engine_up; then
  echo "compose test: skipped: no Docker engine can run here"
  exit 77
fi
if ! docker_can_run_containers; then
  echo "compose test: skipped: the engine is up but cannot run a container here (see its log)"
  exit 77
fi

echo "== intersection in containers"
"$ACTFORMER_ROOT/scripts/compose" intersection --modes active --frames "$frames" --out "$work/compose" --image "$tag" --net 10.79.0
echo "== secure in containers"
"$ACTFORMER_ROOT/scripts/compose" secure --modes active --frames "$frames" --out "$work/secure" --image "$tag" --no-build --net 10.79.0
for log in "$work"/secure/5cars_active/{world,ego,conductor,agent_1,agent_2,agent_3,agent_4}.log; do
  grep -q "DDS-Security on" "$log" || { echo "compose test: $log: not secure"; exit 1; }
done
echo "== all-egos in containers"
"$ACTFORMER_ROOT/scripts/compose" all-egos --modes active --frames 10 --out "$work/all_egos" --image "$tag" --no-build --net 10.79.0
/usr/bin/python3 - "$work/all_egos/3cars_active/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
egos = s["per_ego"]
bad = [e for e in egos if e.get("frames_complete") != 10 or e.get("partner_outcomes", {}).get("ok") != 20]
print(f"all-egos: {len(egos)} egos, frames complete {[e.get('frames_complete') for e in egos]}, "
      f"partners ok {[e.get('partner_outcomes', {}).get('ok') for e in egos]}")
sys.exit(1 if len(egos) != 3 or bad else 0)
PY
echo "== intersection on localhost"
ACTFORMER_DOMAIN=79 "$build/sim_harness/actformer_launch" --modes active --frames "$frames" --transport udp --out "$work/local" >"$work/local.log" 2>&1 ||
  { tail -n 20 "$work/local.log"; exit 1; }

# Every partner outcome that is not ok, by frame and partner (records.pb
# through actformer_records --json), so a failure says where it happened.
not_ok_outcomes() {
  "$build/ego/actformer_records" --json "$1/records.pb" >"$1/records.jsonl"
  /usr/bin/python3 - "$1/records.jsonl" "$2" <<'PY'
import json, sys
found = 0
for line in open(sys.argv[1]):
    record = json.loads(line)
    for p in record.get("partners", []):
        outcome = p.get("outcome", "not_asked")
        if outcome != "ok":
            found += 1
            print(f"  frame {record.get('frameId', 0)}: agent_{p.get('agentId', 0)} {outcome}")
print(f"{sys.argv[2]}: {found} partner outcomes not ok")
PY
}

echo "== compare"
not_ok_outcomes "$work/compose/5cars_active" compose
not_ok_outcomes "$work/secure/5cars_active" secure
/usr/bin/python3 - "$work/compose/5cars_active/summary.json" "$work/local/5cars_active/summary.json" "$frames" <<'PY'
import json, sys
compose, local, frames = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
failures = []
def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok: failures.append(what)
outcomes = compose["partner_outcomes"]
check(compose["frames_complete"] == frames, f"compose: {compose['frames_complete']}/{frames} frames complete")
check(set(outcomes) == {"ok"} and outcomes["ok"] == 4 * frames, f"compose: every partner answered every frame: {outcomes}")
for key in ("ap50", "ap70", "n_act_per_frame"):
    check(abs(compose[key] - local[key]) <= 0.01 * max(1.0, abs(local[key])), f"{key}: compose {compose[key]:.4f}, localhost {local[key]:.4f}")
for key in ("request", "response", "total"):
    c, l = compose["bytes_per_frame"][key], local["bytes_per_frame"][key]
    check(abs(c - l) <= 0.01 * l, f"bytes/frame {key}: compose {c:.0f}, localhost {l:.0f}")
sys.exit(1 if failures else 0)
PY
/usr/bin/python3 - "$work/secure/5cars_active/summary.json" "$work/local/5cars_active/summary.json" "$frames" <<'PY'
import json, sys
secure, local, frames = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
checks = [(secure["frames_complete"] == frames, f"secure: {secure['frames_complete']}/{frames} frames complete"),
          (secure["partner_outcomes"] == {"ok": 4 * frames}, f"secure: every partner answered every frame: {secure['partner_outcomes']}")]
checks += [(abs(secure[k] - local[k]) <= 0.01 * max(1.0, abs(local[k])), f"{k}: secure {secure[k]:.4f}, localhost {local[k]:.4f}")
           for k in ("ap50", "ap70", "n_act_per_frame")]
for ok, what in checks: print(("ok    " if ok else "FAIL  ") + what)
sys.exit(0 if all(ok for ok, _ in checks) else 1)
PY
