#!/usr/bin/env bash
# Validation report: set-up, package the FMU, run every scenario of
# scenarios/ through it with fmpy and write results/report/report.md (with
# PNG plots and CSV data per run); prints the metric table (model, paper's
# simulation, experiment, target).
#
# The report's tuning section reads results/tuning.json, written by
# tools/tune_pid.py (a few minutes per mode). It is run here when that file
# is missing, or always with --tune. Other arguments go to validation.report
# (e.g. --set pid.elbow.kp=13 to preview candidate defaults).
set -euo pipefail
cd "$(dirname "$0")/.."
tune=0
args=()
for a in "$@"; do
    if [[ $a == --tune ]]; then tune=1; else args+=("$a"); fi
done
bash scripts/setup.sh
bash scripts/package.sh
if ((tune)) || [[ ! -f results/tuning.json ]]; then
    echo "== tools/tune_pid.py (paper mode)"
    .venv/bin/python tools/tune_pid.py --mode paper
fi
.venv/bin/python -m validation.report "${args[@]+"${args[@]}"}"
