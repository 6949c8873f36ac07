#!/usr/bin/env bash
# Validation report: set-up, package the FMU, run every scenario of
# scenarios/ through it with fmpy and write results/report/report.md (with
# PNG plots and CSV data per run); prints the metric table (model, paper's
# simulation, experiment, target). Extra arguments go to validation.report.
# The tuning results in the report come from results/tuning.json, written by
# `.venv/bin/python tools/tune_pid.py` (a few minutes; not rerun here).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/package.sh
.venv/bin/python -m validation.report "$@"
