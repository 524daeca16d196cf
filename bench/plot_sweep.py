#!/usr/bin/python3
"""Plots a launcher sweep folder (sweep.csv, eps_sweep.csv) into PNGs:
bytes per frame against N_car, AP against N_car, and AP against bytes for
the eps sweep. Uses Debian's python3-matplotlib.

  /usr/bin/python3 bench/plot_sweep.py runs/sweep
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def by_mode(rows):
    modes = {}
    for r in rows:
        modes.setdefault(r["mode"], []).append(r)
    for rs in modes.values():
        rs.sort(key=lambda r: int(r["n_cars"]))
    return modes


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "."
    rows = read(os.path.join(folder, "sweep.csv"))
    modes = by_mode(rows)

    fig, ax = plt.subplots(figsize=(6, 4))
    for mode, rs in modes.items():
        if mode == "single":
            continue
        rs = [r for r in rs if float(r["bytes_total"]) > 0]  # a log axis cannot show zero
        ax.plot([int(r["n_cars"]) for r in rs], [float(r["bytes_total"]) / 1e6 for r in rs], "o-", label=mode)
    ax.set_yscale("log")
    ax.set_xlabel("N_car")
    ax.set_ylabel("MB per frame (pose + request + response)")
    ax.set_title("Bytes per frame against the number of cars")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "bytes_vs_ncar.png"), dpi=120)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for key, ax in zip(["ap50", "ap70"], axes):
        for mode, rs in modes.items():
            ax.plot([int(r["n_cars"]) for r in rs], [float(r[key]) for r in rs], "o-", label=mode)
        ax.set_xlabel("N_car")
        ax.set_ylabel(key.replace("ap", "AP@0."))
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle("Vehicle AP against the number of cars")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "ap_vs_ncar.png"), dpi=120)

    eps_path = os.path.join(folder, "eps_sweep.csv")
    if os.path.exists(eps_path):
        eps_rows = sorted(read(eps_path), key=lambda r: float(r["bytes_total"]))
        fig, ax = plt.subplots(figsize=(6, 4))
        for key in ["ap50", "ap70"]:
            ax.plot([float(r["bytes_total"]) / 1e6 for r in eps_rows], [float(r[key]) for r in eps_rows], "o-",
                    label=key.replace("ap", "AP@0."))
        for r in eps_rows:
            ax.annotate("eps=" + r["eps"], (float(r["bytes_total"]) / 1e6, float(r["ap50"])), fontsize=7)
        ax.set_xlabel("MB per frame")
        ax.set_ylabel("AP")
        ax.set_title("AP against bytes, active mode, eps sweep")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(folder, "ap_vs_bytes_eps.png"), dpi=120)
    print("plots written to", folder)


if __name__ == "__main__":
    main()
