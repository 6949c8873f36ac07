#!/usr/bin/env bash
# Fuzzes the FMI C API with libFuzzer: fuzz/fuzz_targets/api_sequence.rs
# (FMI 2.0 call sequences on several instances, Co-Simulation and Model
# Exchange), fmi3_sequence.rs (the same for FMI 3.0) and deserialize.rs (FMU
# state blobs). Stable Rust: the libfuzzer-sys crate builds libFuzzer itself, and
# SanitizerCoverage is switched on with LLVM flags (cargo fuzz would need
# nightly for -Zsanitizer). No AddressSanitizer: the FMU's unsafe code is
# checked under valgrind instead (scripts/valgrind.sh); the fuzz targets
# build with debug assertions and overflow checks, and any panic aborts.
#
#   bash scripts/fuzz.sh [seconds per target]   (default: $FUZZ_SECONDS or 60)
#
# First replays every input in fuzz/regressions/<target>/ (past findings,
# committed as regression tests), then fuzzes from fuzz/corpus/<target>/
# (kept between runs, not committed). A crash is written to
# fuzz/artifacts/<target>/ and fails the script; copy it into
# fuzz/regressions/<target>/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-${FUZZ_SECONDS:-60}}
triple=x86_64-unknown-linux-gnu
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares"
# --target keeps RUSTFLAGS off the build scripts, which must not be instrumented.
(cd fuzz && cargo build --release --bins --target "$triple" -q)
bin=fuzz/target/$triple/release

status=0
for target in api_sequence fmi3_sequence deserialize; do
    mkdir -p "fuzz/corpus/$target" "fuzz/artifacts/$target"
    regressions=(fuzz/regressions/"$target"/*)
    if [[ -e ${regressions[0]} ]]; then
        echo "fuzz $target: replaying ${#regressions[@]} regression inputs"
        "$bin/$target" "${regressions[@]}" >/dev/null 2>&1 || {
            echo "fuzz $target: a regression input fails again" >&2
            status=1
        }
    fi
    log=fuzz/artifacts/$target/last-run.log
    if "$bin/$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="fuzz/artifacts/$target/" \
        "fuzz/corpus/$target" >"$log" 2>&1; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
        corpus=$(ls "fuzz/corpus/$target" | wc -l)
        echo "fuzz $target: ${seconds} s, $runs runs, $speed exec/s, $cov, corpus $corpus, no crash"
    else
        echo "fuzz $target: FAILED; see $log and fuzz/artifacts/$target/" >&2
        grep -E 'panicked|ERROR|SUMMARY|Test unit written' "$log" >&2 || tail -30 "$log" >&2
        status=1
    fi
done
exit $status
