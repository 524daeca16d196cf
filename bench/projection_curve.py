#!/usr/bin/python3
"""The projected codec on the shipped network's features: AP against k for
both fits of actformer_fit_projection (energy: PCA of the served channels;
decoded: what the ego decodes, with the projection's own decoder), beside
fp16. 5 cars, active, lockstep, --backbone net. The projections are fitted
on --fit-seed and measured on --seed, so no projection sees the frames it
is scored on. Writes projection.csv, projection.md and projection.png into
OUT. Uses Debian's python3-matplotlib.

  /usr/bin/python3 bench/projection_curve.py build runs/projection-curve [--frames 40] [--seed 1] [--fit-seed 101]
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandwidth_curve  # noqa: E402
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RANKS = (4, 8, 12, 16, 32)
OBJECTIVES = ("energy", "decoded")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("build")
    p.add_argument("out")
    p.add_argument("--cars", type=int, default=5)
    p.add_argument("--frames", type=int, default=40)
    p.add_argument("--seed", type=int, default=1, help="the world the runs are scored on")
    p.add_argument("--fit-seed", type=int, default=101, help="the world the projections are fitted on")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    launch = ["--backbone", "net", "--seed", str(a.seed)]
    arms = [("fp16", 0, "")] + [("projected", k, o) for o in OBJECTIVES for k in RANKS]
    rows = []
    for i, (codec, k, objective) in enumerate(arms):
        print(f"[{i + 1}/{len(arms)}] {codec} k={k or '-'} {objective}", flush=True)
        fit_args = ["--backbone", "net", "--seed", str(a.fit_seed), "--objective", objective] if k else []
        r = bandwidth_curve.run_arm(a.build, a.out, codec, k, 0, a.cars, a.frames, launch, fit_args, f"_{objective}" if k else "")
        r["objective"] = objective or "-"
        rows.append(r)
    with open(os.path.join(a.out, "projection.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fp16 = rows[0]
    lines = ["| codec | fit | k | frames | AP@0.5 | AP@0.7 | vs fp16 (pts) | total/frame |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['codec']} | {r['objective']} | {r['k'] or '-'} | {r['complete']} | {r['ap50']:.3f} | {r['ap70']:.3f} | "
                     f"{100 * (r['ap50'] - fp16['ap50']):+.1f} | {r['bytes'] / 1e3:.0f} kB |")
    table = "\n".join(lines)
    open(os.path.join(a.out, "projection.md"), "w").write(table + "\n")
    print(table)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for objective in OBJECTIVES:
        rs = [r for r in rows if r["objective"] == objective]
        ax.plot([r["k"] for r in rs], [r["ap50"] for r in rs], "o-", label=f"projected, {objective} fit")
    ax.axhline(fp16["ap50"], color="black", lw=1, label=f"fp16 (32 channels, {fp16['bytes'] / 1e3:.0f} kB/frame)")
    ax.axhline(fp16["ap50"] - 0.02, color="grey", ls="--", lw=0.8, label="fp16 - 2 pts")
    for r in rows[1:]:
        if r["objective"] == "decoded":
            ax.annotate(f"{r['bytes'] / 1e3:.0f} kB", (r["k"], r["ap50"]), textcoords="offset points", xytext=(4, -12), fontsize=8)
    ax.set_xscale("log", base=2)
    ax.set_xticks(RANKS)
    ax.set_xticklabels([str(k) for k in RANKS])
    ax.set_xlabel("k, channels sent per sample")
    ax.set_ylabel("AP@0.5")
    ax.set_title(f"Projected codec on the shipped network, {a.cars} cars, seed {a.seed}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "projection.png"), dpi=110)
    print(os.path.join(a.out, "projection.png"))


if __name__ == "__main__":
    sys.exit(main())
