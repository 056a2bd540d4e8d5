#!/usr/bin/env bash
# Sets up (packages, build) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
ctest --test-dir build -j"$(nproc)" --output-on-failure --timeout 600
# A second compiler computes the same bits: the shipped cases' hashes from a Clang build.
scripts/setup.sh --clang
build-clang/bin/test_determinism_golden
