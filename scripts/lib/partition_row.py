#!/usr/bin/python3
"""The partition row of the link table, from one run of
`scripts/v2x-links partition-bench`: agent_2 partitioned, then healed.

  partition_row.py RECORDS_TOOL RUN_OUT

Prints, as a table row:
  frames in deadline       frames complete / recorded (summary.json)
  agent_2 in the outage    agent_2's outcomes from the partition to the heal
  first asked after heal   the first frame after the heal whose request went
                           to agent_2 (outcome not no_pose), its outcome and
                           its request-to-response time
  strays after heal        parts from agent_2 that reached the ego after the
                           heal for a frame it had given up on (older than
                           the first asked after the heal): ego_stats.json
                           recent_strays (the newest 64 strays)
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runs  # noqa: E402


def main():
    tool, out = sys.argv[1], sys.argv[2]
    folder = runs.run_folder(out, 5)
    summary = json.load(open(os.path.join(folder, "summary.json")))
    events = [json.loads(line) for line in open(os.path.join(folder, "fault_events.jsonl")) if line.strip()]
    cut = next(e["wall_time_ns"] for e in events if e["action"] == "partition")
    heal = next(e["wall_time_ns"] for e in events if e["action"] == "heal")
    text = subprocess.run([tool, os.path.join(folder, "records.pb"), "--json"], capture_output=True, text=True, check=True).stdout
    records = [json.loads(line) for line in text.splitlines() if line.strip()]
    outage, first = {}, None
    for r in records:
        wall = int(r["wallTimeNs"])
        p = next((p for p in r["partners"] if p["agentId"] == 2), None)
        outcome = p["outcome"] if p else "absent"
        if cut <= wall <= heal:
            outage[outcome] = outage.get(outcome, 0) + 1
        if wall > heal and first is None and p and outcome != "no_pose":
            first = (int(r["frameId"]), outcome, p.get("requestToResponseMs", float("nan")), (wall - heal) / 1e9)
    stats = json.load(open(os.path.join(folder, "ego_stats.json")))
    strays = [s for s in stats.get("recent_strays", []) if s["agent_id"] == 2 and s["arrived_ns"] > heal and
              (first is None or s["frame_id"] < first[0])]
    outage_text = " ".join(f"{k}:{v}" for k, v in sorted(outage.items()))
    first_text = "never" if first is None else f"frame {first[0]}, {first[3]:.2f} s after the heal: {first[1]}, {first[2]:.0f} ms"
    print("| link | fault | frames in deadline | agent_2 from partition to heal | first frame asked after the heal | "
          "parts of abandoned frames after the heal |")
    print("|---|---|---|---|---|---|")
    print(f"| v2x27 | agent_2 partitioned 3 s (t = 4 to 7 s) | {summary['frames_complete']}/{summary['frames_recorded']} | "
          f"{outage_text} | {first_text} | {len(strays)} (of {stats.get('stray_responses', 0)} strays in the run) |")
    return 0 if first is not None and first[1] == "ok" and not strays else 1


if __name__ == "__main__":
    sys.exit(main())
