#!/usr/bin/python3
"""Plots the image backbone's training curve (the CSV actformer_train_backbone
--curve writes) into a PNG: training and held-out loss per epoch, and on
held-out images the vehicle IoU and the depth error within 30 m. Uses
Debian's python3-matplotlib.

  /usr/bin/python3 bench/plot_backbone_training.py models/backbone.curve.csv docs/figures/backbone_training.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(curve, png):
    with open(curve) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{curve}: no epochs")
    epoch = [int(r["epoch"]) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    fig, (loss, quality) = plt.subplots(1, 2, figsize=(11, 4))
    loss.plot(epoch, col("train_loss"), "o-", label="training images")
    loss.plot(epoch, col("heldout_loss"), "s-", label="held-out images")
    loss.set_yscale("log")
    loss.set_xlabel("epoch")
    loss.set_ylabel("weighted squared error per pixel")
    loss.set_title(f"loss ({col('seconds')[-1]:.0f} s of training)")
    loss.legend()
    quality.plot(epoch, col("heldout_vehicle_iou"), "o-", label="vehicle IoU (share >= 0.5)")
    quality.plot(epoch, col("heldout_depth_error_30m"), "s-", label="depth error / depth, within 30 m")
    quality.set_ylim(0, 1.02)
    quality.set_xlabel("epoch")
    quality.set_title("held-out images")
    quality.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
