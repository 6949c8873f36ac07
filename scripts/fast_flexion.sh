#!/usr/bin/env bash
# Builds the FMU and simulates the paper's fast elbow flexion and back:
# writes results/fast_flexion.csv and results/fast_flexion.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/package.sh
.venv/bin/python scripts/fast_flexion.py "$@"
