#!/usr/bin/python3
"""Plots the curves of a rockblast laboratory test (calib-ucs, calib-brazil) into a PNG.

    /usr/bin/python3 tools/plot_calibration.py OUT_DIR [OUT_DIR ...] [--png FILE]

OUT_DIR is the --out folder of `rockblast run` (result.h5 and summary.json). One run gives
OUT_DIR/calibration.png: stress against axial (and lateral) strain, cracks against strain and
the crack map over the final disk positions. Several runs are overlaid in the curve panels
(e.g. a loading-rate study) and written to --png. Uses Debian's python3-matplotlib and
python3-h5py.
"""
import argparse
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import numpy as np  # noqa: E402


def load(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    lab = summary["modules"]["dem"].get("lab_test")
    if lab is None:
        sys.exit(f"{run_dir}: not a laboratory test (no modules.dem.lab_test in summary.json)")
    with h5py.File(os.path.join(run_dir, "result.h5"), "r") as h5:
        curve = {k: h5["logs/lab_curve"][k][:] for k in h5["logs/lab_curve"]}
        cracks = {k: h5["logs/cracks"][k][:] for k in h5["logs/cracks"]}
        frames = h5["frames/disks"]
        last = frames["time_s"].shape[0] - 1
        disks = {k: frames[k][last] for k in ("x_m", "y_m", "radius_m", "broken_bonds")}
    return summary, lab, curve, cracks, disks


def label_of(run_dir, lab):
    name = os.path.basename(os.path.normpath(run_dir))
    return f"{name} ({lab['strain_rate_per_s']:g}/s)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--png", help="output file (default: RUN/calibration.png of the first run)")
    ap.add_argument("--dpi", type=int, default=110)
    args = ap.parse_args()
    data = [load(r) for r in args.runs]
    kind = data[0][1]["kind"]
    fig, ax = plt.subplots(1, 3, figsize=(16, 5.2))
    for k, (run, (summary, lab, curve, cracks, disks)) in enumerate(zip(args.runs, data)):
        label = label_of(run, lab)
        e = curve["axial_strain"] * 1e3
        s = curve["stress_pa"] * 1e-6
        line, = ax[0].plot(e, s, label=label)
        if kind == "uniaxial":
            ax[0].plot(-curve["lateral_strain"] * 1e3, s, "--", color=line.get_color(),
                       label="lateral strain (as -strain)" if k == 0 else None)
        ax[1].plot(e, curve["tensile_cracks"], color=line.get_color(),
                   label=f"tensile, {label}")
        if curve["shear_cracks"].max() > 0:
            ax[1].plot(e, curve["shear_cracks"], ":", color=line.get_color(),
                       label=f"shear, {label}")
    summary, lab, curve, cracks, disks = data[0]
    if kind == "uniaxial":
        ax[0].set_xlabel("strain (1e-3): axial > 0, lateral (dashed) < 0")
        ax[0].set_ylabel("axial stress (MPa)")
        title = (f"UCS {lab['ucs_pa'] * 1e-6:.1f} MPa, E50 {lab['youngs_modulus_pa'] * 1e-9:.1f} GPa,"
                 f" nu50 {lab['poissons_ratio']:.3f}")
    else:
        ax[0].set_xlabel("diametral strain (1e-3)")
        ax[0].set_ylabel("2F/(pi D t) (MPa)")
        title = (f"sigma_t {lab['tensile_strength_pa'] * 1e-6:.2f} MPa, "
                 f"{100 * lab['central_band_fraction']:.0f} % of broken bonds within 0.1 D of the axis")
    ax[0].set_title(title)
    ax[0].grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("axial strain (1e-3)" if kind == "uniaxial" else "diametral strain (1e-3)")
    ax[1].set_ylabel("cracks (broken bonds; no shear crack unless shown)")
    ax[1].grid(alpha=0.3)
    ax[1].legend(fontsize=7)
    # Crack map over the final disks.
    a = ax[2]
    x, y, r = disks["x_m"] * 1e3, disks["y_m"] * 1e3, disks["radius_m"] * 1e3
    a.scatter(x, y, s=0.5, c="0.8", linewidths=0)
    for t, color, name in ((1.0, "tab:blue", "tensile"), (2.0, "tab:red", "shear")):
        m = cracks["type"] == t
        cx, cy = cracks["x_m"][m] * 1e3, cracks["y_m"][m] * 1e3
        h = 0.5 * cracks["length_m"][m] * 1e3
        ang = cracks["angle_rad"][m]
        segs = np.stack([np.stack([cx - h * np.cos(ang), cy - h * np.sin(ang)], 1),
                         np.stack([cx + h * np.cos(ang), cy + h * np.sin(ang)], 1)], 1)
        a.add_collection(LineCollection(segs, colors=color, linewidths=0.8,
                                        label=f"{name} ({m.sum()})"))
    a.set_aspect("equal")
    a.set_xlim(x.min() - 2, x.max() + 2)
    a.set_ylim(y.min() - 2, y.max() + 2)
    a.set_xlabel("x (mm)")
    a.set_ylabel("y (mm)")
    a.set_title(f"cracks at t = {summary['t_end_s'] * 1e3:.3f} ms")
    a.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    out = args.png or os.path.join(args.runs[0], "calibration.png")
    fig.savefig(out, dpi=args.dpi)
    print(out)


if __name__ == "__main__":
    main()
