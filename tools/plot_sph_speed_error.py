#!/usr/bin/env python3
"""Speed against error of the gas module: reads the CSV written by `bench_sph --table` and draws,
for Sod and Sedov, the L1 density error and the wall time per particle-step (1 and 2 threads)
against the particle count. Usage: tools/plot_sph_speed_error.py [bench/sph_table.csv] [out.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "bench/sph_table.csv"
    out = sys.argv[2] if len(sys.argv) > 2 else "bench/sph_speed_error.png"
    rows = list(csv.DictReader(open(src)))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    goals = {"sod": [(720, 0.0034), (1440, 0.0018)], "sedov": [(10000, 0.15)]}
    for ax, case in zip(axes, ["sod", "sedov"]):
        sel = [r for r in rows if r["case"] == case]
        if not sel:
            continue
        one = sorted((r for r in sel if r["threads"] == "1"), key=lambda r: int(r["particles"]))
        n = [int(r["particles"]) for r in one]
        l1 = [float(r["l1_rho"]) for r in one]
        ax.loglog(n, l1, "o-", color="C0", label="L1(rho), window (volume-weighted)")
        if case == "sedov":
            ax.loglog(n, [float(r["l1_alt"]) for r in one], "s--", color="C0", alpha=0.6,
                      label="L1(rho), radial profile")
        for res, goal in goals[case]:
            # Sod goals are given at a resolution along the tube, not a particle count.
            x = [int(r["particles"]) for r in one if int(r["resolution"]) == res] if case == "sod" else [res]
            if x:
                ax.plot(x, [goal], "k*", ms=10, label="goal" if res == goals[case][0][0] else None)
        ax.set_xlabel("gas particles")
        ax.set_ylabel("L1 density error")
        ax.set_title({"sod": "Sod, t = 0.2 (window -0.4..0.4)",
                      "sedov": "Sedov gamma = 1.4, t = 0.1 (r <= 1.25 R)"}[case])
        ax2 = ax.twinx()
        for th, mk in (("1", "^"), ("2", "v")):
            t = sorted((r for r in sel if r["threads"] == th), key=lambda r: int(r["particles"]))
            ax2.loglog([int(r["particles"]) for r in t],
                       [float(r["ns_per_particle_step"]) for r in t], mk + ":", color="C3",
                       label=f"ns / particle-step, {th} thread(s)")
        ax2.axhline(150, color="C3", lw=0.8, alpha=0.5, ls="--")
        ax2.text(ax.get_xlim()[0], 160, " 150 ns goal (2 threads)", color="C3", fontsize=7)
        ax2.set_ylim(100, 1e4)
        ax2.set_ylabel("wall time per particle-step, ns", color="C3")
        h1, l1_ = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1_ + l2, fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
