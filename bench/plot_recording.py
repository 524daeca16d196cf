#!/usr/bin/python3
"""A picture of a recording as a viewer lays it out: the ego's cameras
(Image panels), the fused BEV with detections and truth, the interest
maps that chose what to ask each partner (3D panel, Grid layers), and the
bytes each partner sent over the run (Plot panel). It reads only what
tools/node/dump_frame.mjs took out of the run.mcap (with @mcap/core and
each channel's own schema), so it shows what the file holds.

  node tools/node/dump_frame.mjs RUN/run.mcap --frame 10 --out /tmp/frame
  /usr/bin/python3 bench/plot_recording.py /tmp/frame docs/figures/recording_layout.png
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CAMERAS = ["CAM_FRONT_LEFT", "CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_LEFT", "CAM_BACK", "CAM_BACK_RIGHT"]


def bev(ax, grid, title, cmap, vmax=1.0):
    cells = np.array(grid["cells"]).reshape(grid["rows"], grid["columns"])  # [y][x]
    x0, y0 = grid["origin"]
    x1, y1 = x0 + grid["columns"] * grid["cell"][0], y0 + grid["rows"] * grid["cell"][1]
    # Ego x up, y to the left, as the project's PNGs.
    ax.imshow(cells.T, origin="lower", extent=[y0, y1, x0, x1], cmap=cmap, vmin=0, vmax=vmax, interpolation="nearest")
    ax.set_xlim(y1, y0)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def box_outline(b):
    c, s = math.cos(b["yaw"]), math.sin(b["yaw"])
    pts = []
    for dl, dw in [(0.5, 0.5), (0.5, -0.5), (-0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)]:
        x = b["x"] + c * dl * b["length"] - s * dw * b["width"]
        y = b["y"] + s * dl * b["length"] + c * dw * b["width"]
        pts.append((y, x))
    return zip(*pts)


def main():
    src, out = sys.argv[1], sys.argv[2]
    grids = json.load(open(os.path.join(src, "grids.json")))
    boxes = json.load(open(os.path.join(src, "boxes.json")))
    series = json.load(open(os.path.join(src, "series.json")))
    interests = sorted(k for k in grids if k.startswith("interest_"))
    fig = plt.figure(figsize=(15, 9.5))
    top = fig.add_gridspec(2, 3, left=0.02, right=0.98, top=0.95, bottom=0.62, wspace=0.03, hspace=0.15)
    for i, name in enumerate(CAMERAS):
        ax = fig.add_subplot(top[i // 3, i % 3])
        path = os.path.join(src, "camera_%s.jpg" % name)
        if os.path.exists(path):
            ax.imshow(mpimg.imread(path))
        ax.set_title("/ego_0/camera/%s" % name, fontsize=8)
        ax.axis("off")
    bottom = fig.add_gridspec(2, 4, left=0.03, right=0.98, top=0.57, bottom=0.05, wspace=0.15, hspace=0.2,
                              width_ratios=[2, 1, 1, 2.2])
    ax = fig.add_subplot(bottom[:, 0])
    bev(ax, grids["fused_bev"], "/ego_0/fused_bev, detections (red), ground_truth (green)", "gray")
    limits = ax.get_xlim(), ax.get_ylim()
    for b in boxes.get("ground_truth", []):
        ax.plot(*box_outline(b), color=(0.1, b["green"], 0.1), lw=1.2)
    for b in boxes.get("detections", []):
        ax.plot(*box_outline(b), color="red", lw=1.2)
    ax.plot([0], [0], marker="^", color="orange", ms=8)
    ax.set_xlim(limits[0])
    ax.set_ylim(limits[1])
    for i, key in enumerate(interests[:4]):
        ax = fig.add_subplot(bottom[i // 2, 1 + i % 2])
        bev(ax, grids[key], "/ego_0/" + key.replace("_agent", "/agent"), "viridis")
    ax = fig.add_subplot(bottom[:, 3])
    for agent, values in sorted(series["bytes_received"].items()):
        ax.plot(series["frame"][:len(values)], [v / 1e6 for v in values], label=agent, marker=".")
    ax.set_xlabel("frame")
    ax.set_ylabel("MB received")
    ax.set_title("/ego_0/stats.partners[:]{agent_id==K}.bytes_received", fontsize=8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.suptitle("run.mcap as a viewer lays it out (Image, 3D with Grid layers, Plot panels)", fontsize=11)
    fig.savefig(out, dpi=80)
    print("wrote", out)


if __name__ == "__main__":
    main()
