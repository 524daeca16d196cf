#!/usr/bin/python3
"""Every vehicle an ego, as N grows: lockstep runs with --egos all at
N = --cars (2,3,5,10) in --modes (single, all_hit, active, feature_map),
one launcher sweep, then the table. Per run:
  mean AP / worst AP  AP@0.5 over the egos (each graded in its own BEV range)
  >= single           egos whose AP@0.5 is at least their own single-mode AP
  total/f             bytes per frame over every link (the sum of every ego's
                      poses and responses received and requests sent)
  per vehicle/f       total/f / N: what a vehicle sends, and receives, on average
  serve p99           the agents' serving time, p99 over every answer (ms)
  CPU s/veh-frame     CPU seconds of the vehicle processes (not the world) /
                      (N x frames), from the launcher's wait4
Then, side by side in one invocation:
  - the vehicle process against two processes per vehicle (--separate-roles)
    at N = --compare-cars in active mode with --compare-backbone, at
    --compare-frames and 3x as many, two runs each, alternating: CPU per
    vehicle-frame over the whole run, and what one more frame costs (the
    difference of the two lengths, without the processes' start);
  - the agents' serve p99 at the largest N in active mode with one ego
    (--egos 0) against every vehicle an ego (from the sweep): how serving
    grows with the egos asking.
--receive-budget BYTES adds a sweep of active mode with every ego's receive
budget at BYTES (what all its partners' responses may cost a frame; rows
"active@<kB>k"), and its ratios beside active's.
--skip-sweep reads earlier sweeps from OUT/sweep (and OUT/sweep_budget)
instead of running them; --skip-compare leaves out the side-by-side runs.
The tables are printed and written to OUT/all_egos.md.

  /usr/bin/python3 bench/all_egos_scale.py build runs/all_egos --cars 2,3,5,10 --frames 10
"""
import argparse
import json
import os
import subprocess
import sys


def launch(build, out, args):
    cmd = [os.path.join(build, "sim_harness", "actformer_launch"), "--out", out, "--egos", "all", "--deadline-ms", "30000"] + args
    print("$", " ".join(cmd), file=sys.stderr, flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def summaries(out):
    with open(os.path.join(out, "summary.json")) as f:
        top = json.load(f)
    return top.get("runs", [top])


def vehicles_cpu_s(run):
    return sum(s for name, s in run.get("cpu_s", {}).items() if name != "world")


def cpu_per_vehicle_frame(run):
    return vehicles_cpu_s(run) / (run["n_cars"] * run["frames"])


def compare_vehicle_process(a, say):
    """The vehicle process against two processes per vehicle: each arm at
    --compare-frames and at 3x as many, twice, alternating. A process pays
    its start (libraries, the network, its DDS participants) once, whatever
    the run's length; the difference of the two lengths is what a frame costs."""
    short, long_ = a.compare_frames, 3 * a.compare_frames
    cpu = {}
    for repeat in range(2):
        for arm, extra in (("vehicle", []), ("separate", ["--separate-roles"])):
            for frames in (short, long_):
                out = os.path.join(a.out, f"compare_{arm}_{frames}f_{repeat}")
                launch(a.build, out, ["--cars", str(a.compare_cars), "--modes", "active", "--frames", str(frames), "--image-size",
                                      str(a.image_size), "--backbone", a.compare_backbone] + extra)
                cpu.setdefault((arm, frames), []).append(vehicles_cpu_s(summaries(out)[0]))
    mean = {k: sum(v) / len(v) for k, v in cpu.items()}
    n = a.compare_cars
    say(f"\nN = {n}, active, --backbone {a.compare_backbone}: CPU s per vehicle-frame, vehicle process against ego + agent processes "
        f"(two runs each, alternating)")
    def row(label, v, s):
        say(f"{label:<28} {v:>8.3f} {s:>9.3f} {v / s:>6.2f}")

    say(f"{'':<28} {'vehicle':>8} {'separate':>9} {'ratio':>6}")
    for frames in (short, long_):
        row(f"whole run, {frames} frames", *(mean[(arm, frames)] / (n * frames) for arm in ("vehicle", "separate")))
    row(f"a frame ({long_} - {short} frames)",
        *((mean[(arm, long_)] - mean[(arm, short)]) / (n * (long_ - short)) for arm in ("vehicle", "separate")))


LINES = []


def say(text=""):
    """Prints a line of the report and keeps it for OUT/all_egos.md."""
    print(text, flush=True)
    LINES.extend(text.split("\n"))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("out")
    p.add_argument("--cars", default="2,3,5,10")
    p.add_argument("--modes", default="single,all_hit,active,feature_map")
    p.add_argument("--frames", type=int, default=10)
    p.add_argument("--image-size", type=int, default=400)
    p.add_argument("--compare-cars", type=int, default=3)
    p.add_argument("--compare-backbone", default="net")
    p.add_argument("--compare-frames", type=int, default=20)
    p.add_argument("--receive-budget", type=int, default=0)
    p.add_argument("--skip-sweep", action="store_true")
    p.add_argument("--skip-compare", action="store_true")
    a = p.parse_args()
    common = ["--frames", str(a.frames), "--image-size", str(a.image_size)]
    sweep = os.path.join(a.out, "sweep")
    if not a.skip_sweep:
        launch(a.build, sweep, ["--sweep-cars", a.cars, "--modes", a.modes] + common)
    runs = summaries(sweep)
    if a.receive_budget > 0:
        budgeted = os.path.join(a.out, "sweep_budget")
        if not a.skip_sweep:
            launch(a.build, budgeted, ["--sweep-cars", a.cars, "--modes", "active", f"--ego-arg=--receive-budget={a.receive_budget}"] + common)
        label = f"active@{a.receive_budget // 1000}k"
        for r in summaries(budgeted):
            r["mode"] = label
            runs.append(r)
        runs.sort(key=lambda r: r["n_cars"])
    single = {r["n_cars"]: {e["ego_id"]: e["ap50"] for e in r["per_ego"] if "ap50" in e} for r in runs if r["mode"] == "single"}
    say(f"\n{'N':>3} {'mode':<12} {'mean AP':>8} {'worst AP':>8} {'>= single':>9} {'total/f':>12} {'per vehicle/f':>13} "
          f"{'serve p99':>9} {'CPU s/veh-frame':>15}")
    for r in runs:
        egos = [e for e in r["per_ego"] if "ap50" in e]
        own = single.get(r["n_cars"], {})
        at_least = sum(1 for e in egos if e["ego_id"] in own and e["ap50"] >= own[e["ego_id"]] - 1e-9)
        serve = r["all_egos"]["stages_ms"].get("agent_serve", {}).get("p99", 0.0)
        total = r["all_egos"]["bytes_per_frame"]
        say(f"{r['n_cars']:>3} {r['mode']:<12} {r['egos_mean']['ap50']:>8.3f} {r['egos_worst_ap50']:>8.3f} "
              f"{at_least:>4}/{len(egos):<4} {total:>12.0f} {total / r['n_cars']:>13.0f} {serve:>9.2f} {cpu_per_vehicle_frame(r):>15.3f}")
    ratios = {}
    for mode in ("all_hit", "feature_map"):
        for r in runs:
            if r["mode"] == mode:
                ratios.setdefault(r["n_cars"], {})[mode] = r["all_egos"]["bytes_per_frame"]
    say(f"\n{'N':>3} {'active / all_hit':>17} {'active / feature_map':>21}")
    for r in runs:
        if r["mode"].startswith("active") and r["n_cars"] in ratios:
            base = ratios[r["n_cars"]]
            act = r["all_egos"]["bytes_per_frame"]
            say(f"{r['n_cars']:>3} {act / base.get('all_hit', float('nan')):>17.3f} {act / base.get('feature_map', float('nan')):>21.4f}  {r['mode']}")
    if a.skip_compare:
        write_report(a.out)
        return

    compare_vehicle_process(a, say)

    n = max(int(c) for c in a.cars.split(","))
    one = os.path.join(a.out, "one_ego")
    cmd_extra = ["--cars", str(n), "--modes", "active"] + common
    subprocess.run([os.path.join(a.build, "sim_harness", "actformer_launch"), "--out", one, "--deadline-ms", "30000", "--egos", "0"] + cmd_extra,
                   check=True, stdout=subprocess.DEVNULL)
    single_ego = summaries(one)[0]
    all_egos = next(r for r in runs if r["n_cars"] == n and r["mode"] == "active")
    say(f"\nN = {n}, active: agent serve p99 / p50 (ms), queue wait p99 (ms)")
    for label, r in (("1 ego asking", single_ego), (f"{n - 1} egos asking", all_egos)):
        st = r["all_egos"]["stages_ms"]
        say(f"  {label:<16} serve {st['agent_serve']['p99']:.2f} / {st['agent_serve']['p50']:.2f}   queue {st['agent_queue']['p99']:.2f}")
    ratio = all_egos["all_egos"]["stages_ms"]["agent_serve"]["p99"] / single_ego["all_egos"]["stages_ms"]["agent_serve"]["p99"]
    say(f"  serve p99 ratio {ratio:.2f} (goal <= {n - 1})")
    write_report(a.out)


def write_report(out):
    with open(os.path.join(out, "all_egos.md"), "w") as f:
        f.write("```\n" + "\n".join(LINES).strip("\n") + "\n```\n")


if __name__ == "__main__":
    main()
