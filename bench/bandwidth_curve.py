#!/usr/bin/python3
"""AP against bytes per frame at 5 cars (active, lockstep): codecs (fp16,
int8, the projected codec at k = 4, 8, 16, 32) and per-partner byte budgets.
Fits the projections with actformer_fit_projection first (seeded: the same
scenario and flags give the same model). Writes curve.csv, curve.md and
curve.png into OUT. Uses Debian's python3-matplotlib.

  /usr/bin/python3 bench/bandwidth_curve.py build runs/bandwidth-curve [--cars 5] [--frames 20]

The features are the simulated backbone's (the default): they are rank 16
by construction, so k = 16 is lossless. bench/projection_curve.py measures
the projected codec on the shipped network's features.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "lib"))
import runs  # noqa: E402
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNLIMITED = 0
ARMS = [("fp16", 0, b) for b in (UNLIMITED, 100_000, 50_000)] + \
       [("int8", 0, b) for b in (UNLIMITED,)] + \
       [("projected", 32, UNLIMITED)] + \
       [("projected", 16, UNLIMITED)] + \
       [("projected", 8, b) for b in (UNLIMITED, 25_000)] + \
       [("projected", 4, UNLIMITED)]


def fit(build, out, k, fit_args=(), tag=""):
    """The feature model with a rank-k projection (actformer_fit_projection with fit_args), fitted once."""
    path = os.path.join(out, "models", f"k{k}{tag}.pbtxt")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([os.path.join(build, "sim_harness", "actformer_fit_projection"), "--rank", str(k), "--out", path, *fit_args],
                       check=True, stdout=subprocess.DEVNULL)
    return path


def run_arm(build, out, codec, k, budget, cars, frames, launch_args=(), fit_args=(), tag=""):
    name = f"{codec}{k or ''}{tag}_b{budget // 1000 if budget else 'none'}"
    folder = os.path.join(out, name)
    args = [os.path.join(build, "sim_harness", "actformer_launch"), "--modes", "active", "--cars", str(cars), "--frames",
            str(frames), "--out", folder, "--codec", codec, *launch_args]
    if k:
        model = fit(build, out, k, fit_args, tag)
        args += [f"--ego-arg=--model={model}", f"--agent-arg=--model={model}"]
    if budget:
        args.append(f"--ego-arg=--byte-budget={budget}")
    with open(folder + ".log", "w") as log:
        subprocess.run(args, check=True, stdout=log, stderr=subprocess.STDOUT)
    s = runs.summary(folder, cars)
    return {"arm": name, "codec": codec, "k": k, "budget": budget, "ap50": s["ap50"], "ap70": s["ap70"],
            "n_act": s["n_act_per_frame"], "bytes": s["bytes_per_frame"]["total"],
            "complete": f"{s['frames_complete']}/{s['frames_recorded']}"}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("build")
    p.add_argument("out")
    p.add_argument("--cars", type=int, default=5)
    p.add_argument("--frames", type=int, default=20)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for i, (codec, k, budget) in enumerate(ARMS):
        print(f"[{i + 1}/{len(ARMS)}] {codec} k={k or '-'} budget={budget or 'none'}", flush=True)
        rows.append(run_arm(a.build, a.out, codec, k, budget, a.cars, a.frames))
    with open(os.path.join(a.out, "curve.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| codec | k | budget/partner | frames | AP@0.5 | AP@0.7 | N_act | total/frame |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['codec']} | {r['k'] or '-'} | {r['budget'] // 1000 if r['budget'] else 'none'}"
                     f"{' kB' if r['budget'] else ''} | {r['complete']} | {r['ap50']:.3f} | {r['ap70']:.3f} | {r['n_act']:.0f} | "
                     f"{r['bytes'] / 1e3:.0f} kB |")
    table = "\n".join(lines)
    open(os.path.join(a.out, "curve.md"), "w").write(table + "\n")
    print(table)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key in dict.fromkeys((r["codec"], r["k"]) for r in rows):
        rs = sorted((r for r in rows if (r["codec"], r["k"]) == key), key=lambda r: r["bytes"])
        label = key[0] + (f" k={key[1]}" if key[1] else "")
        ax.plot([r["bytes"] / 1e3 for r in rs], [r["ap50"] for r in rs], "o-", label=label)
    ax.axvline(1000, color="grey", ls="--", lw=0.8)
    ax.text(1000, ax.get_ylim()[0], " 1 MB", color="grey", va="bottom")
    ax.set_xscale("log")
    ax.set_xlabel("total bytes per frame (kB, log)")
    ax.set_ylabel("AP@0.5")
    ax.set_title(f"Active selection at {a.cars} cars: AP against bytes")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "curve.png"), dpi=110)
    print(os.path.join(a.out, "curve.png"))


if __name__ == "__main__":
    sys.exit(main())
