#!/usr/bin/python3
"""Pictures of a blast run (gas-coupled or pressure pulse) from its output folder.

usage: tools/plot_blast.py OUT_DIR [--times-us 15 45 100] [--gas-times-us 240 480] [--zoom-m 0.02]

Reads OUT_DIR/result.h5 (also the file of a killed run) and writes, in OUT_DIR:
  cracks.png          crack maps at --times-us (tensile red, shear blue, as the paper's Figs. 6, 8)
  crack_count.png     cracks against time, by mode, and (coupled runs) with gas or without
  crack_radius.png    cracks against distance from the borehole centre, by mode
  gas_rock.png        (coupled runs) the gas (red) over the disks (yellow) and the cracks at
                      --gas-times-us in a 40 mm window, as the paper's Figs. 9 and 10
  energy.png          (coupled runs) where the explosive's energy went, against time
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import EllipseCollection, LineCollection
import numpy as np


def crack_segments(c, sel):
    half = 0.5 * c["length_m"][sel]
    dx, dy = half * np.cos(c["angle_rad"][sel]), half * np.sin(c["angle_rad"][sel])
    xs, ys = c["x_m"][sel], c["y_m"][sel]
    return np.stack([np.stack([xs - dx, ys - dy], 1), np.stack([xs + dx, ys + dy], 1)], 1)


def nearest_frame(times, t):
    return int(np.argmin(np.abs(times - t)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--times-us", type=float, nargs="*", default=None,
                    help="times of the crack maps in microseconds (default: 20, 40, 100 and the end, "
                         "or 3 spread over a run shorter than 100 us)")
    ap.add_argument("--gas-times-us", type=float, nargs="*", default=None,
                    help="times of the gas pictures in microseconds (default: 240 and 480, or the "
                         "middle and the end of a shorter run)")
    ap.add_argument("--zoom-m", type=float, default=None, help="half-width of the crack maps, m")
    ap.add_argument("--gas-window-m", type=float, default=0.02,
                    help="half-width of the gas pictures, m (the paper's Figs. 9, 10: 0.02)")
    a = ap.parse_args()
    path = os.path.join(a.out_dir, "result.h5")
    with h5py.File(path, "r", swmr=True) as f:
        S = {k: f["series/" + k][:] for k in f["series"].keys()}
        log = f["logs/cracks"]
        c = {k: log[k][:] for k in log.keys()}
        radius = f["static/disk_radius_m"][:]
        fd = f["frames/disks"]
        disk_t = fd["time_s"][:]
        x0, y0 = fd["x_m"][0, :], fd["y_m"][0, :]
        coupled = "frames/gas" in f and "dem.gas_tensile_cracks" in S
        gas_t = f["frames/gas/time_s"][:] if coupled else None

        n = min(len(v) for v in S.values())
        S = {k: v[:n] for k, v in S.items()}
        t_us = S["time_s"] * 1e6
        extent = np.max(np.hypot(x0, y0) + radius)
        end_us = t_us[-1]
        # Default maps: the shock out (20 µs), back (40 µs), and later, as the paper's Figs. 6, 8.
        if a.times_us:
            times = a.times_us
        elif end_us >= 100.0:
            times = [20.0, 40.0, 100.0, end_us]
        else:
            times = [end_us * q for q in (0.15, 0.45, 1.0)]

        # Crack maps.
        fig, axes = plt.subplots(1, len(times), figsize=(5 * len(times), 5.4), squeeze=False)
        for ax, tu in zip(axes[0], times):
            sel = c["time_s"] <= tu * 1e-6
            colours = np.where(c["type"][sel] == 1, "tab:red", "tab:blue")
            ax.add_patch(plt.Circle((0, 0), extent, color="khaki", zorder=0))
            ax.add_collection(LineCollection(crack_segments(c, sel), colors=colours, linewidths=0.6))
            lim = a.zoom_m if a.zoom_m else extent * 1.02
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            ax.set_aspect("equal")
            nts, nss = int(np.sum(c["type"][sel] == 1)), int(np.sum(c["type"][sel] == 2))
            ax.set_title(f"t = {tu:.0f} µs: {nts} tensile (red), {nss} shear (blue)", fontsize=10)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, "cracks.png"), dpi=130)
        plt.close(fig)

        # Crack count against time.
        nt, ns = S["dem.tensile_cracks"], S["dem.shear_cracks"]
        fig, axes = plt.subplots(1, 2 if coupled else 1, figsize=(12 if coupled else 6, 4.2),
                                 squeeze=False)
        ax = axes[0][0]
        ax.plot(t_us, nt + ns, "k", label="all")
        ax.plot(t_us, nt, "tab:red", label="tensile")
        ax.plot(t_us, ns, "tab:blue", label="shear")
        ax.set_xlabel("time (µs)")
        ax.set_ylabel("number of cracks")
        ax.set_title("by mode")
        ax.legend()
        ax.grid(alpha=0.3)
        if coupled:
            ax = axes[0][1]
            gt, gs = S["dem.gas_tensile_cracks"], S["dem.gas_shear_cracks"]
            ax.plot(t_us, nt + ns - gt - gs, "tab:purple", label="no gas on either disk (shock)")
            ax.plot(t_us, gt + gs, "tab:green", label="gas had touched a disk")
            ax.set_xlabel("time (µs)")
            ax.set_ylabel("number of cracks")
            ax.set_title("shock or gas: was gas on either disk when the bond failed?", fontsize=10)
            ax.set_yscale("symlog", linthresh=10.0)  # the gas's cracks are few
            ax.legend()
            ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, "crack_count.png"), dpi=130)
        plt.close(fig)

        # Cracks against radius.
        r = np.hypot(c["x_m"], c["y_m"])
        bins = np.linspace(0.0, extent, 37)
        fig, ax = plt.subplots(figsize=(6, 4))
        for kind, colour, label in ((1, "tab:red", "tensile"), (2, "tab:blue", "shear")):
            ax.hist(r[c["type"] == kind] * 1e3, bins=bins * 1e3, histtype="step", color=colour,
                    label=label, linewidth=1.5)
        ax.set_xlabel("distance from the borehole centre (mm)")
        ax.set_ylabel(f"cracks per {bins[1] * 1e3:.1f} mm ring")
        ax.set_title(f"cracks to t = {end_us:.0f} µs")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, "crack_radius.png"), dpi=130)
        plt.close(fig)

        if not coupled:
            print("wrote cracks.png, crack_count.png and crack_radius.png in", a.out_dir)
            return

        # Gas over the rock.
        gas_times = a.gas_times_us
        if not gas_times:
            gas_times = [240.0, 480.0] if end_us >= 479.0 else [0.5 * end_us, end_us]
        w = a.gas_window_m
        fig, axes = plt.subplots(1, len(gas_times), figsize=(6 * len(gas_times), 6.2), squeeze=False)
        for ax, tu in zip(axes[0], gas_times):
            kd, kg = nearest_frame(disk_t, tu * 1e-6), nearest_frame(gas_t, tu * 1e-6)
            xd, yd = fd["x_m"][kd, :], fd["y_m"][kd, :]
            near = (np.abs(xd) < w * 1.05) & (np.abs(yd) < w * 1.05)
            ax.add_collection(EllipseCollection(2 * radius[near], 2 * radius[near], 0.0, units="x",
                                                offsets=np.stack([xd[near], yd[near]], 1),
                                                transOffset=ax.transData, facecolors="khaki",
                                                edgecolors="darkgoldenrod", linewidths=0.2))
            sel = c["time_s"] <= disk_t[kd]
            colours = np.where(c["type"][sel] == 1, "tab:red", "tab:blue")
            ax.add_collection(LineCollection(crack_segments(c, sel), colors=colours, linewidths=0.5))
            xg, yg = f["frames/gas/x_m"][kg, :], f["frames/gas/y_m"][kg, :]
            ax.plot(xg, yg, ".", color="red", markersize=1.2, label="gas particles")
            ax.set_xlim(-w, w)
            ax.set_ylim(-w, w)
            ax.set_aspect("equal")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.set_title(f"gas (red) over the rock at {disk_t[kd] * 1e6:.0f} µs", fontsize=10)
            ax.legend(loc="upper right", fontsize=8, markerscale=6)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, "gas_rock.png"), dpi=130)
        plt.close(fig)

        # Energies.
        fig, ax = plt.subplots(figsize=(7, 4.4))
        e0 = S["sph.total_energy_j"][0]
        for key, label, colour in (("sph.internal_energy_j", "gas internal", "tab:orange"),
                                   ("sph.kinetic_energy_j", "gas kinetic", "tab:red"),
                                   ("dem.kinetic_energy_j", "rock kinetic", "tab:green"),
                                   ("dem.strain_energy_j", "rock strain", "tab:olive"),
                                   ("dem.dissipated_energy_j", "rock dissipated (bonds, friction)", "tab:brown"),
                                   ("coupling.dissipated_energy_j", "dissipated in gas-rock contacts", "tab:gray")):
            if key in S:
                ax.plot(t_us, S[key] * 1e-3, color=colour, label=label)
        ax.axhline(e0 * 1e-3, color="k", linestyle=":", label="explosive energy")
        ax.set_xlabel("time (µs)")
        ax.set_ylabel("energy (kJ per m of thickness)")
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_xlim(0.0, end_us)
        ax.set_title("linear to 1 µs, logarithmic beyond", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, "energy.png"), dpi=130)
        plt.close(fig)
    print("wrote cracks.png, crack_count.png, crack_radius.png, gas_rock.png and energy.png in",
          a.out_dir)


if __name__ == "__main__":
    main()
