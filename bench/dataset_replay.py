#!/usr/bin/python3
"""What replaying a recorded dataset costs: the simulator exports a scene as
V2X-Sim (JPEG, as the real dataset ships) and OPV2V (PNG), each is replayed
with actformer_launch --dataset, and the same scene runs live, side by side
in one invocation: 5 agents at 400 x 224, active mode, lockstep, the
shipped network on every vehicle.

Per arm, from the run's summary.json (means over every frame and vehicle):
  grab ms      the vehicle's own grab: rendering (live), or reading and
               decoding its 6 images (replay)
  backbone ms  the network on those images
  frame ms     the ego's frame, WorldState to detections
  period ms    wall time per frame (the run's wall time / frames)
  grab/frame   grab ms / frame ms: the goal is at most 10% for V2X-Sim
  agents' grab ms  the partners' own grab (agent_render), mean

  /usr/bin/python3 bench/dataset_replay.py build runs/replay --frames 100
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, "tests", "e2e", "small_intersection.pbtxt")


def run(args, log):
    with open(log, "w") as out:
        code = subprocess.run(args, stdout=out, stderr=subprocess.STDOUT).returncode
    if code != 0:
        sys.exit(f"{' '.join(args)} failed ({code}); see {log}")


def launch(build, work, name, source, frames):
    out = os.path.join(work, name)
    run([os.path.join(build, "sim_harness", "actformer_launch"), "--modes", "active", "--frames", str(frames), "--backbone", "net",
         "--out", out] + source, out + ".log")
    with open(os.path.join(out, "5cars_active", "summary.json")) as f:
        return json.load(f)


def row(name, s):
    st = s["stages_ms"]
    grab, backbone, frame = st["own_render"]["mean"], st["own_backbone"]["mean"], st["total"]["mean"]
    period = 1000.0 * s["wall_s"] / max(1, s["frames_recorded"])
    return (f"| {name} | {s['frames_recorded']} | {grab:.1f} | {backbone:.1f} | {frame:.1f} | {period:.0f} | "
            f"{100 * grab / frame:.1f}% | {st['agent_render']['mean']:.1f} | {s['ap50']:.3f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("build")
    p.add_argument("work")
    p.add_argument("--frames", type=int, default=100)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    export = os.path.join(a.build, "datasets", "actformer_export")
    arms = []
    for fmt, extra in (("v2x-sim", []), ("opv2v", [])):
        folder = os.path.join(a.work, "export-" + fmt)
        run([export, "--format", fmt, "--scenario", SCENARIO, "--frames", str(a.frames), "--out", folder] + extra, folder + ".log")
        arms.append((f"replay {fmt}", ["--dataset", folder, "--format", fmt]))
    arms.insert(0, ("live (simulator)", ["--scenario", SCENARIO]))
    lines = ["| arm | frames | grab ms | backbone ms | frame ms | period ms | grab/frame | agents' grab ms | AP@0.5 |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, source in arms:
        lines.append(row(name, launch(a.build, a.work, name.split()[0] + "-" + name.split()[-1].strip("()"), source, a.frames)))
    table = "\n".join(lines) + "\n"
    print(table)
    with open(os.path.join(a.work, "dataset_replay.md"), "w") as f:
        f.write(table)


if __name__ == "__main__":
    main()
