#!/usr/bin/python3
"""What recording and watching a run cost: the same lockstep active run at
--cars, side by side in one invocation (the arms alternate, --repeats times
each):
  plain     no recording
  mcap      --mcap (run.mcap with images: the ego's, and every partner's
            own cameras and poses, merged in at the end)
  ego_mcap  the ego alone records (--ego-arg=--mcap=...: no partner files,
            no merge), as --mcap did before partners recorded themselves
  live      --foxglove-ws with a viewer subscribed to every channel
            (tools/node/check_foxglove_ws.mjs, reading all the time)
  stalled   --foxglove-ws with a viewer that subscribes, then stops reading
            (tools/node/stalled_viewer.mjs)
  mcap_at_capture  --mcap, the partners writing each frame as soon as they
            captured it (--agent-record-at-capture), not once the ego
            published its detections of it
  mcap@W    --mcap with images at most W pixels wide (--record-image-width W,
            which every partner is given too): e.g. mcap@200

Per arm, the median over its runs of:
  frame p50      the ego's frame latency (records' total_ms: tick to detections)
  period p50     the wall time between consecutive finished frames, which
                 also holds what runs after the detections (records,
                 recording, FrameDone): in lockstep this is what a recorder
                 would slow
  vs plain       period p50 / plain's
  MB             run.mcap's size
  sent/dropped   the live view's messages sent and dropped (ego_stats.json)

  /usr/bin/python3 bench/recording_overhead.py build runs/recording --cars 5 --frames 20 --repeats 3 [--arms plain,mcap]

run.mcap holds the ego's channels and, merged in when the run ends, every
partner's own cameras and poses.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARMS = ["plain", "mcap", "mcap_at_capture", "ego_mcap", "live", "stalled"]


def records(build, run):
    tool = os.path.join(build, "ego", "actformer_records")
    out = subprocess.run([tool, os.path.join(run, "records.pb"), "--json"], capture_output=True, text=True, check=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def viewer(arm, port, log):
    if arm == "live":
        script = ["check_foxglove_ws.mjs", "--url", "ws://127.0.0.1:%d" % port, "--expect-topics", "/ego_0/stats",
                  "--min-messages", "1000000", "--timeout-s", "600"]
    elif arm == "stalled":
        script = ["stalled_viewer.mjs", "--url", "ws://127.0.0.1:%d" % port]
    else:
        return None
    return subprocess.Popen(["node", os.path.join(ROOT, "tools", "node", script[0])] + script[1:], stdout=log, stderr=subprocess.STDOUT)


def arm_kind(arm):
    """An arm's name without its width: mcap@200 is an mcap arm."""
    return arm.split("@")[0]


def one_run(a, arm, index):
    out = os.path.join(a.out, "%s_%d" % (arm.replace("@", "_w"), index))
    port = a.port + index * len(a.arms) + a.arms.index(arm)
    width, arm = (arm.split("@") + [None])[:2][1], arm_kind(arm)
    command = [os.path.join(a.build, "sim_harness", "actformer_launch"), "--cars", str(a.cars), "--frames", str(a.frames),
               "--modes", "active", "--domain", str(a.domain + index % 50), "--out", out]
    ego_only = os.path.join(a.out, "%s_%d.run.mcap" % (arm, index))
    if arm in ("mcap", "mcap_at_capture"):
        command.append("--mcap")
    if arm == "mcap_at_capture":
        command.append("--agent-arg=--agent-record-at-capture")
    if width:
        command.append("--ego-arg=--record-image-width=" + width)
    if arm == "ego_mcap":
        command.append("--ego-arg=--mcap=" + ego_only)
    if arm in ("live", "stalled"):
        command += ["--foxglove-ws", str(port)]
    os.makedirs(a.out, exist_ok=True)
    with open(out + ".log", "w") as log, open(out + ".viewer.log", "w") as vlog:
        child = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
        watcher = viewer(arm, port, vlog)
        code = child.wait()
        if watcher:
            watcher.kill()
            watcher.wait()
    if code != 0:
        sys.exit("%s run %d failed; see %s.log" % (arm, index, out))
    run = os.path.join(out, "%dcars_active" % a.cars)
    recs = records(a.build, run)
    stamps = sorted(int(r["wallTimeNs"]) for r in recs)
    periods = [(b - c) / 1e6 for c, b in zip(stamps, stamps[1:])]
    stats = json.load(open(os.path.join(run, "ego_stats.json")))
    live = stats.get("recording", {}).get("foxglove_ws", {})
    mcap = ego_only if arm == "ego_mcap" else os.path.join(run, "run.mcap")
    return {"arm": arm if not width else "%s@%s" % (arm, width), "frame_p50": statistics.median(r["latency"]["totalMs"] for r in recs),
            "period_p50": statistics.median(periods), "mb": os.path.getsize(mcap) / 1e6 if os.path.exists(mcap) else 0.0,
            "sent": live.get("sent", 0), "dropped": live.get("dropped", 0)}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("build")
    p.add_argument("out")
    p.add_argument("--cars", type=int, default=5)
    p.add_argument("--frames", type=int, default=20)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--domain", type=int, default=140)
    p.add_argument("--port", type=int, default=28700)
    p.add_argument("--arms", default=",".join(ARMS), help="the arms to run, of " + ",".join(ARMS) + " (plain first)")
    a = p.parse_args()
    arms = a.arms = a.arms.split(",")
    if arms[0] != "plain" or any(arm_kind(arm) not in ARMS or (arm_kind(arm) != arm and not arm.split("@")[1].isdigit()) for arm in arms):
        sys.exit("--arms: plain first, then any of " + ",".join(ARMS) + " (mcap@W: at most W pixels wide)")
    results = []
    for i in range(a.repeats):
        for arm in arms:
            results.append(one_run(a, arm, i))
            print("run %d %-8s period p50 %.1f ms" % (i, arm, results[-1]["period_p50"]), file=sys.stderr)
    rows = {arm: [r for r in results if r["arm"] == arm] for arm in arms}
    med = lambda arm, key: statistics.median(r[key] for r in rows[arm])
    base = med("plain", "period_p50")
    lines = ["| arm | frame p50 ms | period p50 ms | vs plain | run.mcap MB | live sent | live dropped |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for arm in arms:
        lines.append("| %s | %.1f | %.1f | %.3f | %.1f | %d | %d |" % (arm, med(arm, "frame_p50"), med(arm, "period_p50"),
                                                                     med(arm, "period_p50") / base, med(arm, "mb"),
                                                                     med(arm, "sent"), med(arm, "dropped")))
    table = "\n".join(lines)
    print("%d cars, %d lockstep frames, active, %d runs per arm, medians\n\n%s" % (a.cars, a.frames, a.repeats, table))
    with open(os.path.join(a.out, "recording_overhead.json"), "w") as f:
        json.dump({"runs": results, "table": table}, f, indent=1)


if __name__ == "__main__":
    main()
