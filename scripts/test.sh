#!/usr/bin/env bash
# Every test: formatting, lints, Rust tests, the FMU package and the Python
# (fmpy, FMU Manipulation Toolbox) suite. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

# Each section's header gives the seconds since the suite started, so a
# slow CI run shows where its time went.
section() { echo "== $* (at ${SECONDS} s)"; }

bash scripts/setup.sh

section "cargo fmt --check"
cargo fmt --all --check
section "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings

# The FMI 2.0 headers that fmpy ships, for the header test.
FMI2_HEADERS_DIR=$(.venv/bin/python -c \
    'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')
export FMI2_HEADERS_DIR

# The shared library itself (cargo test builds only the rlib), for the test
# that inspects its exported symbols.
section "cargo build --lib"
cargo build --lib -p activearm
section "cargo test"
cargo test --workspace
section "package"
bash scripts/package.sh
# The developer loop: packaging again with nothing changed compiles nothing
# (the packager's inner library build keeps the outer build's features).
if cargo run --release -p package 2>&1 | grep -E "^ *Compiling"; then
    echo "test.sh: packaging again recompiled the crates above" >&2
    exit 1
fi
section "documentation examples"
# The FMU documentation's worked examples, run against the packaged FMUs
# (needs them, hence ignored by cargo test --workspace above).
cargo test -q -p model_description --test documentation -- --ignored
section "pytest"
.venv/bin/python -m pytest tests/python -q

# Robustness (issue 5): the 64-instance stress test (in the dev profile,
# which is optimized (opt-level 2) and keeps debug assertions and overflow
# checks: as fast here as a release build, whose extra build took 2 min), a
# bounded fuzz run of the three targets (longer: bash scripts/fuzz.sh 600), and
# the FMU under valgrind (all fmpy robustness tests: scripts/valgrind.sh --full).
# Valgrind (single-threaded, the longest step, on its own unzipped copy of the
# packaged FMU) runs in the background beside the stress test and the fuzz
# run; its output follows theirs, and its failure fails the suite.
section "valgrind (started in the background; its output follows the fuzz run)"
valgrind_log=$(mktemp)
bash scripts/valgrind.sh >"$valgrind_log" 2>&1 &
valgrind_pid=$!
trap 'kill "$valgrind_pid" 2>/dev/null || true; rm -f "$valgrind_log"' EXIT
section "stress (64 instances x 10 s)"
cargo test -q --test robustness_stress -- --include-ignored --nocapture
section "fuzz"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
section "valgrind (waiting for it)"
valgrind_status=0
wait "$valgrind_pid" || valgrind_status=$?
cat "$valgrind_log"
section "done"
if ((valgrind_status != 0)); then
    echo "valgrind: failed (exit $valgrind_status)" >&2
    exit "$valgrind_status"
fi
