#!/usr/bin/env python3
"""Woodward and Colella's interacting blast waves at t = 0.038: the gas's density along the tube
(every particle) against the Godunov reference, from the CSV that
`bench_sph --table --only blasts --profiles FILE` writes. Usage:
tools/plot_blast_waves.py FILE [out.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else "bench/figures/sph-blast-waves.png"
    series = {}
    for r in csv.DictReader(open(src)):
        key = (r["kind"], int(r["resolution"]))
        series.setdefault(key, []).append((float(r["x_m"]), float(r["density_kg_per_m3"])))
    ref = [v for (k, _), v in series.items() if k == "reference"]
    sph = sorted((n, v) for (k, n), v in series.items() if k == "sph")
    fig, axes = plt.subplots(2, 1, figsize=(10, 7.5))
    for ax, (lo, hi) in zip(axes, [(0.0, 1.0), (0.55, 0.9)]):
        for (n, pts), colour in zip(sph, ["C3", "C1", "C2", "C0"]):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=1.5, color=colour,
                    label=f"SPH, {n} per unit length ({len(pts)} particles)")
        for pts in ref:
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "k-", lw=0.8,
                    label=f"Godunov reference, {len(pts)} cells")
        ax.set_xlim(lo, hi)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("density (kg/m$^3$)")
    axes[0].legend(loc="upper left", markerscale=6, fontsize=8)
    axes[0].set_title("Interacting blast waves (Woodward & Colella 1984), t = 0.038 s, gamma = 1.4")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print("wrote", out)


if __name__ == "__main__":
    main()
