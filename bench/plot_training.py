#!/usr/bin/python3
"""Plots the selector's training curve (the CSV actformer_train_selector
--curve writes) into a PNG: training and held-out loss per epoch, and on
held-out pairs the share kept at the trained eps with the share of the
oracle's gain (and of its harm) those pairs hold. Uses Debian's
python3-matplotlib.

  /usr/bin/python3 bench/plot_training.py models/selector.curve.csv docs/figures/selector_training.png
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
    fig, (loss, kept) = plt.subplots(1, 2, figsize=(11, 4))
    loss.plot(epoch, col("train_loss"), "o-", label="training frames")
    loss.plot(epoch, col("heldout_loss"), "s-", label="held-out frames")
    loss.set_xlabel("epoch")
    loss.set_ylabel("loss (BCE + pair cost)")
    loss.set_title(f"loss ({col('seconds')[-1]:.0f} s of training)")
    loss.legend()
    kept.plot(epoch, col("heldout_kept"), "o-", label="pairs kept")
    kept.plot(epoch, col("heldout_gain_kept"), "s-", label="oracle gain they hold")
    kept.plot(epoch, col("heldout_hurt_kept"), "^-", label="oracle harm they hold")
    kept.set_ylim(0, 1.02)
    kept.set_xlabel("epoch")
    kept.set_ylabel("share of held-out partner pairs")
    kept.set_title("held out, at the trained eps")
    kept.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
