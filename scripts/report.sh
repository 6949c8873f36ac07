#!/usr/bin/env bash
# Validation report (issue 10): set-up, package the FMU, run every scenario of
# scenarios/ in every mode of scenarios/modes.toml (human = the FMU's
# defaults; the paper's literal controller; paper + derivative filter and
# anti-windup; paper behind activation dynamics and a 25 ms delay) and every
# condition, and the stability grid of scenarios/stability.toml (validation/
# stability.py; the long part, a few minutes); write results/report/report.md
# with plots, CSV data and metrics.csv, and print every metric per mode, in
# sample (the conditions the controllers were tuned on: tuning constraints)
# and out of sample (validation) separately. Also the relaxed forearm against
# MoBL's passive equilibrium (examples/relaxed_forearm.rs) and the accuracy
# of the solver step in every scenario and mode against a 100x finer step
# (validation/convergence.py); report.md includes both, every scenario in
# human mode for each body.preset (issue 12), and the example population
# study's summary and corridors (issue 13).
#
# Nothing here needs results/tuning.json any more (it is shown when present).
# --tune first re-runs tools/tune_pid.py on the paper's literal PID (mode
# `paper`; its pid.* gains are shared by the paper modes; a few minutes);
# human mode has no tuning tool (its servo, internal model and reflex gains
# are not a PID that tool fits). Other arguments go to validation.report, e.g.
# --stability quick (the grid's CI subset) or none, --set pid.elbow.kp=13 to
# preview candidate gains.
set -euo pipefail
cd "$(dirname "$0")/.."
tune=0
args=()
for a in "$@"; do
    if [[ $a == --tune ]]; then tune=1; else args+=("$a"); fi
done
bash scripts/setup.sh
bash scripts/package.sh
if ((tune)); then
    echo "== tools/tune_pid.py (paper mode)"
    .venv/bin/python tools/tune_pid.py --mode paper
fi
mkdir -p results/report
echo "== relaxed forearm (issue 11 point 3)"
cargo run --release --quiet --example relaxed_forearm | tee results/report/relaxed_forearm.txt
echo "== accuracy of the step in every scenario and mode (issue 11 point 5; a few minutes)"
.venv/bin/python -m validation.convergence
.venv/bin/python -m validation.report --body-presets "${args[@]+"${args[@]}"}"
# The example population study (issue 13): its summary and corridors go into
# report.md too (its own files in results/report/study/).
echo "== example population study: examples/braking_population/study.toml (issue 13)"
rm -rf results/report/study
.venv/bin/python -m study examples/braking_population/study.toml --output results/report/study
{
    printf '\n## Example population study (issue 13)\n\n'
    printf 'Run by `bash scripts/study.sh examples/braking_population/study.toml`; '
    printf 'nothing was tuned on it (out of sample for every condition).\n\n'
    sed -e '1d' -e 's#](\([a-z_]*\.png\))#](study/\1)#' -e 's/^## /### /' \
        results/report/study/summary.md
} >>results/report/report.md
