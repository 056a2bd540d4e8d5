#!/usr/bin/python3
"""Pictures of a rock run: the crack map at chosen times and the crack count against time.

usage: tools/plot_blast.py OUT_DIR [--times-us 15 45 100] [--zoom-m 0.02]
Reads OUT_DIR/result.h5 (also the file of a killed run) and writes OUT_DIR/cracks.png and
OUT_DIR/crack_count.png. Tensile cracks are red, shear cracks blue, as in the paper's figures.
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--times-us", type=float, nargs="*", default=None,
                    help="times of the crack maps in microseconds (default: 3 spread over the run)")
    ap.add_argument("--zoom-m", type=float, default=None, help="half-width of the view, m")
    a = ap.parse_args()
    path = os.path.join(a.out_dir, "result.h5")
    with h5py.File(path, "r", swmr=True) as f:
        t = f["series/time_s"][:]
        nt = f["series/dem.tensile_cracks"][:]
        ns = f["series/dem.shear_cracks"][:]
        c = {k: f["logs/cracks/" + k][:] for k in ("time_s", "x_m", "y_m", "angle_rad", "length_m", "type")}
        radius = f["static/disk_radius_m"][:]
        x0 = f["frames/disks/x_m"][0, :]
        y0 = f["frames/disks/y_m"][0, :]
    n = min(len(t), len(nt), len(ns))
    t, nt, ns = t[:n], nt[:n], ns[:n]
    extent = np.max(np.hypot(x0, y0) + radius)
    times = a.times_us if a.times_us else [t[-1] * 1e6 * q for q in (0.15, 0.45, 1.0)]

    fig, axes = plt.subplots(1, len(times), figsize=(5 * len(times), 5.2), squeeze=False)
    for ax, tu in zip(axes[0], times):
        sel = c["time_s"] <= tu * 1e-6
        half = 0.5 * c["length_m"][sel]
        dx, dy = half * np.cos(c["angle_rad"][sel]), half * np.sin(c["angle_rad"][sel])
        xs, ys = c["x_m"][sel], c["y_m"][sel]
        segs = np.stack([np.stack([xs - dx, ys - dy], 1), np.stack([xs + dx, ys + dy], 1)], 1)
        colours = np.where(c["type"][sel] == 1, "tab:red", "tab:blue")
        ax.add_patch(plt.Circle((0, 0), extent, color="khaki", zorder=0))
        ax.add_collection(LineCollection(segs, colors=colours, linewidths=0.6))
        lim = a.zoom_m if a.zoom_m else extent * 1.02
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        nts, nss = int(np.sum(c["type"][sel] == 1)), int(np.sum(c["type"][sel] == 2))
        ax.set_title(f"t = {tu:.0f} us: {nts} tensile (red), {nss} shear (blue)")
        ax.set_xlabel("x (m)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out_dir, "cracks.png"), dpi=130)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t * 1e6, nt + ns, "k", label="all")
    ax.plot(t * 1e6, nt, "tab:red", label="tensile")
    ax.plot(t * 1e6, ns, "tab:blue", label="shear")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("number of cracks")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out_dir, "crack_count.png"), dpi=130)
    print("wrote", os.path.join(a.out_dir, "cracks.png"), "and crack_count.png")


if __name__ == "__main__":
    main()
