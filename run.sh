#!/usr/bin/env bash
# Sets up (packages, build) and runs the default case: the paper's Ø144 mm 1x granite disc under
# a borehole pressure pulse. Extra arguments go to `rockblast run` (e.g. --threads 1).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
build/bin/rockblast run configs/blast-pulse-1x.json --out out/blast-pulse-1x "$@"
