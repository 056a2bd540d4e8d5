#!/usr/bin/env bash
# Sets up (packages, build), runs the default case (the paper's PETN charge detonating in the
# borehole of its Ø144 mm 1x granite disc) and draws its pictures. Extra arguments go to
# `rockblast run` (e.g. --threads 1).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
build/bin/rockblast run configs/blast-1x.json --out out/blast-1x "$@"
/usr/bin/python3 tools/plot_blast.py out/blast-1x
