#!/usr/bin/env bash
# Every benchmark of issues 6 and 10 in one run, on one machine; prints the
# figures and their ratios for two configurations side by side: the
# physiological default (human mode, activation dynamics, 25 ms neural delay)
# and the paper configuration (controller.mode = 1, activation dynamics off,
# neural_delay = 0). Not part of scripts/test.sh: speed is measured here only.
#   1. cargo bench (criterion): derivative evaluation, internal step, one
#      simulated second of the fast flexion, in both configurations (also
#      writes the MuJoCo model).
#   2. bench/c/bench.c: the FMU binary through dlopen at 1, 0.1, 10 ms
#      communication steps and the accuracy of the default solver step (both
#      angles), in both configurations; MuJoCo on the same arm with the paper
#      controller, per step and end to end at the same error, against both.
#   3. bench/fmpy_bench.py: fmpy simulate_fmu beside a trivial FMU, both
#      configurations.
# Environment: BENCH_QUICK=1 shortens every measurement (for a smoke run).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
# MuJoCo is a benchmark-only requirement (bench/requirements.txt).
stamp=.venv/.bench-requirements.sha256
wanted=$(sha256sum bench/requirements.txt | cut -d' ' -f1)
if ! [[ -f $stamp && $(cat "$stamp") == "$wanted" ]]; then
    .venv/bin/python -m pip install -q --disable-pip-version-check -r bench/requirements.txt
    echo "$wanted" >"$stamp"
fi

echo "== machine (load average: $(cut -d" " -f1-3 /proc/loadavg))"
echo "  $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) CPUs; $(rustc --version); $(gcc --version | head -1)"

echo
echo "== 1. cargo bench (criterion)"
criterion_args=()
if [[ ${BENCH_QUICK:-0} == 1 ]]; then
    criterion_args=(--warm-up-time 1 --measurement-time 2)
fi
cargo bench --bench simulation -- "${criterion_args[@]}" 2>&1 |
    grep -Ev '^(Benchmarking|Found [0-9]+ outliers|  [0-9]+ \([0-9.]+%\) (low|high)|Warning: Unable to complete)|^\s+(change:|Performance has|No change in performance|Change within noise)' || true

echo
echo "== building the FMU"
cargo run -q --release -p package >/dev/null
# The target directory as cargo uses it (CARGO_TARGET_DIR if set).
target=$(realpath -m "${CARGO_TARGET_DIR:-target}")
fmu=$target/fmu/ActiveArm.fmu
lib=$target/release/libactivearm.so

out=$target/bench
mkdir -p "$out"
FMPY_C=$(.venv/bin/python -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')
MUJOCO=$(.venv/bin/python -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')
mujoco_so=$(basename "$(ls "$MUJOCO"/libmujoco.so.*)")
gcc -O2 -Wall -Wextra -o "$out/bench" bench/c/bench.c -I"$FMPY_C" -I"$MUJOCO/include" \
    -L"$MUJOCO" -l:"$mujoco_so" -Wl,-rpath,"$MUJOCO" -ldl -lm

# GUID and value references from the FMU's own model description.
read -r -a fmu_args < <(.venv/bin/python - "$fmu" <<'EOF'
import sys
from fmpy import read_model_description
md = read_model_description(sys.argv[1])
refs = {v.name: v.valueReference for v in md.modelVariables}
# The order of VR_NAMES in bench/c/bench.c.
names = ["elbow.target", "elbow.angle", "forearm.angle", "solver.step_size", "neural_delay",
         "pid.elbow.kp", "pid.elbow.ki", "pid.elbow.kd", "pid.forearm.kp", "pid.forearm.ki",
         "pid.forearm.kd", "pid.derivative_filter_time", "controller.mode",
         "activation_dynamics.enabled", "pid.derivative_filter", "pid.anti_windup"]
print(md.guid, *[refs[n] for n in names])
EOF
)

echo
"$out/bench" "$lib" "${fmu_args[0]}" "$out/activearm_mjcf.xml" "$out/activearm_mjcf_frictionless.xml" "${fmu_args[@]:1}"

echo
.venv/bin/python bench/fmpy_bench.py "$fmu"
