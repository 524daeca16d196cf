#!/usr/bin/python3
"""Plots a run folder's stage breakdown (stages.csv, written by the
launcher) into stages.png: per stage, p50 and p99 in milliseconds, a group
of bars per run. Uses Debian's python3-matplotlib.

  /usr/bin/python3 bench/plot_stages.py runs/<folder>
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(folder):
    path = os.path.join(folder, "stages.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no stage times")
    runs = sorted({(r["mode"], int(r["n_cars"])) for r in rows}, key=lambda k: (k[1], k[0]))
    stages = list(dict.fromkeys(r["stage"] for r in rows))
    value = {(r["mode"], int(r["n_cars"]), r["stage"]): (float(r["p50"]), float(r["p99"])) for r in rows}
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(stages) * max(1, len(runs)) + 1.5))
    height = 0.8 / len(runs)
    for i, (mode, cars) in enumerate(runs):
        ys = [s + i * height for s in range(len(stages))]
        p50 = [value.get((mode, cars, st), (0, 0))[0] for st in stages]
        p99 = [value.get((mode, cars, st), (0, 0))[1] for st in stages]
        bars = ax.barh(ys, p99, height, alpha=0.35, label=f"{mode}, {cars} cars: p99")
        ax.barh(ys, p50, height, color=bars.patches[0].get_facecolor()[:3], label=f"{mode}, {cars} cars: p50")
    ax.set_yticks([s + 0.4 - height / 2 for s in range(len(stages))])
    ax.set_yticklabels(stages)
    ax.invert_yaxis()
    ax.set_xlabel("ms")
    ax.set_title("Where a frame's time goes")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(folder, "stages.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
