#!/usr/bin/python3
"""Validation runs of the rock laboratory (not part of ctest): prints Markdown tables for
bench/NOTES.md.

    /usr/bin/python3 tools/calib_study.py seeds [--out DIR] [--threads 2] [--seeds 1 2 3]
        calib-ucs and calib-brazil (paper size, paper 1x micro-parameters) on several packing
        seeds: E, nu, UCS, sigma_t with mean and spread, against the paper and the granite.
    /usr/bin/python3 tools/calib_study.py rate [--out DIR] [--rates 2 1 0.5]
        the same tests at several loading rates: change of the peak when the rate is halved.
    --set key=value (repeatable) is passed to every run, e.g. --set modules.dem.local_damping=0.7.

Runs build/bin/rockblast; every run keeps its folder (result.h5, summary.json, calibration.png).
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin", "rockblast")
PAPER = {"E": 40.1e9, "nu": 0.12, "ucs": 126e6, "st": 7.4e6}
GRANITE = {"E": 41.9e9, "nu": 0.19, "ucs": 161.5e6, "st": 7.3e6}


def run(case, out, threads, sets):
    cmd = [BIN, "run", os.path.join(ROOT, "configs", case), "--out", out, "--threads",
           str(threads), "--log", "warn"]
    for s in sets:
        cmd += ["--set", s]
    print("$", " ".join(cmd), file=sys.stderr, flush=True)
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_calibration.py"), out],
                   check=True, stdout=subprocess.DEVNULL)
    return summary


def check(case, threads, sets):
    cmd = [BIN, "check", os.path.join(ROOT, "configs", case)]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def mean_sd(v):
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, sd


def seeds(args):
    rows = []
    for seed in args.seeds:
        s = [f"modules.dem.specimen.seed={seed}"] + args.set
        u = run("calib-ucs.json", os.path.join(args.out, f"ucs-seed{seed}"), args.threads, s)
        b = run("calib-brazil.json", os.path.join(args.out, f"brazil-seed{seed}"), args.threads, s)
        d = check("calib-ucs.json", args.threads, s)["modules"]["dem"]
        lu, lb = u["modules"]["dem"]["lab_test"], b["modules"]["dem"]["lab_test"]
        rows.append({"seed": seed, "E": lu["youngs_modulus_pa"], "Et": lu["tangent_youngs_modulus_pa"],
                     "nu": lu["poissons_ratio"], "ucs": lu["ucs_pa"], "st": lb["tensile_strength_pa"],
                     "central": lb["central_band_fraction"], "disks": d["disks"],
                     "sf": d["solid_fraction"], "z": d["coordination_number"],
                     "wall_u": u["wall_time_s"], "steps_u": u["steps"], "wall_b": b["wall_time_s"],
                     "ns": u["ns_per_entity_step"]})
    print("\n| seed | disks | solid fraction | coordination | E50 (GPa) | E tangent (GPa) | nu50 "
          "| UCS (MPa) | sigma_t (MPa) | split within 0.1 D | UCS run (s, steps) | Brazil run (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['seed']} | {r['disks']} | {r['sf']:.3f} | {r['z']:.2f} | {r['E'] / 1e9:.1f} | "
              f"{r['Et'] / 1e9:.1f} | {r['nu']:.3f} | {r['ucs'] / 1e6:.1f} | {r['st'] / 1e6:.2f} | "
              f"{100 * r['central']:.0f} % | {r['wall_u']:.1f}, {r['steps_u']} | {r['wall_b']:.1f} |")
    print("\n| property | ours (mean ± sd over seeds) | paper's numerical | ours vs paper | "
          "Barre granite | ours vs granite |")
    print("|---|---|---|---|---|---|")
    for key, name, scale, unit in (("E", "E (secant at 50 %)", 1e-9, "GPa"), ("nu", "nu (secant at 50 %)", 1, ""),
                                   ("ucs", "UCS", 1e-6, "MPa"), ("st", "sigma_t", 1e-6, "MPa")):
        m, sd = mean_sd([r[key] for r in rows])
        p, g = PAPER[key], GRANITE[key]
        fmt = ".3f" if key == "nu" else ".1f" if key != "st" else ".2f"
        print(f"| {name} | {m * scale:{fmt}} ± {sd * scale:{fmt}} {unit} | {p * scale:{fmt}} {unit} | "
              f"{100 * (m / p - 1):+.0f} % | {g * scale:{fmt}} {unit} | {100 * (m / g - 1):+.0f} % |")


def rate(args):
    rows = []
    for r in args.rates:
        s = [f"modules.dem.lab_test.strain_rate_per_s={r}", f"time.end_s={0.02 / r}"] + args.set
        u = run("calib-ucs.json", os.path.join(args.out, f"ucs-rate{r:g}"), args.threads, s)
        b = run("calib-brazil.json", os.path.join(args.out, f"brazil-rate{r:g}"), args.threads, s)
        lu, lb = u["modules"]["dem"]["lab_test"], b["modules"]["dem"]["lab_test"]
        rows.append((r, lu["ucs_pa"], lu["youngs_modulus_pa"], lu["poissons_ratio"],
                     lb["tensile_strength_pa"], u["wall_time_s"], u["steps"]))
    print("\n| strain rate (1/s) | UCS (MPa) | change vs twice the rate | E50 (GPa) | nu50 | "
          "sigma_t (MPa) | change vs twice the rate | UCS run (s, steps) |")
    print("|---|---|---|---|---|---|---|---|")
    prev = None
    for row in rows:
        r, ucs, e, nu, st, wall, steps = row
        du = f"{100 * (ucs / prev[1] - 1):+.2f} %" if prev and abs(prev[0] - 2 * r) < 1e-12 else ""
        ds = f"{100 * (st / prev[4] - 1):+.2f} %" if prev and abs(prev[0] - 2 * r) < 1e-12 else ""
        print(f"| {r:g} | {ucs / 1e6:.2f} | {du} | {e / 1e9:.2f} | {nu:.3f} | {st / 1e6:.3f} | {ds} | "
              f"{wall:.1f}, {steps} |")
        prev = row
    runs = [os.path.join(args.out, f"ucs-rate{r:g}") for r in args.rates]
    png = os.path.join(args.out, "ucs-rates.png")
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_calibration.py"), *runs,
                    "--png", png], check=True, stdout=subprocess.DEVNULL)
    print(f"\n(curves overlaid in {png})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("study", choices=["seeds", "rate"])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "calib-study"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--rates", type=float, nargs="+", default=[2.0, 1.0, 0.5])
    ap.add_argument("--set", action="append", default=[], help="override for every run")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    {"seeds": seeds, "rate": rate}[args.study](args)


if __name__ == "__main__":
    main()
