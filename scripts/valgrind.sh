#!/usr/bin/env bash
# Memcheck (valgrind) of the packaged FMU, driven two ways:
#  1. tests/c/harness.c (plain C, dlopen): every error and every definite
#     leak fails;
#  2. the fmpy robustness tests (tests/python/test_robustness.py) in Python.
#     CPython and numpy have their own valgrind reports (uninitialised reads
#     in the interpreter, by design), so the XML report is filtered: an
#     error fails the run if any frame of its stack lies in ActiveArm.so;
#     the others are counted and listed as "outside the FMU".
#
#   bash scripts/valgrind.sh          the C harness + a fast fmpy subset (suite)
#   bash scripts/valgrind.sh --full   the C harness + every fmpy robustness test
# Needs target/fmu/ActiveArm.fmu (scripts/package.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

command -v valgrind >/dev/null || {
    echo "valgrind: not installed (apt-get install valgrind)" >&2
    exit 1
}
full=0
[[ ${1:-} == --full ]] && full=1

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unzip -q target/fmu/ActiveArm.fmu -d "$work/fmu"
headers=$(.venv/bin/python -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')
gcc -std=c99 -Wall -Wextra -Werror -pedantic -O1 -g -I "$headers" tests/c/harness.c \
    -o "$work/harness" -ldl -lm

echo "== valgrind: C harness"
# One run: its log holds the errors (which fail it) and the leak summary.
harness_status=0
HARNESS_KEEP_LIBRARY=1 valgrind --error-exitcode=1 --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect \
    --log-file="$work/harness.log" "$work/harness" "$work/fmu" || harness_status=$?
grep -E 'ERROR SUMMARY|definitely lost|indirectly lost' "$work/harness.log" \
    | sed 's/^==[0-9]*== /valgrind: /'
if ((harness_status != 0)); then
    cat "$work/harness.log" >&2
    exit "$harness_status"
fi

echo "== valgrind: fmpy robustness tests"
# (Each initialization runs the stability analysis, a second or two under
# valgrind: the subset keeps the wrong-state calls of fmi2DoStep only;
# --full runs them all.)
selection=(-k "corrupt or null_callbacks or unknown or absurd or bad_steps or recovers or every_call_in_every_state and doStep")
((full)) && selection=()
export ACTIVEARM_FMU=$PWD/target/fmu/ActiveArm.fmu
# Every instance starts at elbow 90°, where the given gains suffice, with
# controller.check_vehicle_loads off: one loop analysis per initialization
# instead of a gain search and the two vehicle-load analyses (fmpy unloads
# the library with each instance, so the process-wide memo of the choice does
# not help; see tests/python/test_robustness.py). The C harness initializes
# with the defaults, vehicle loads included.
export ACTIVEARM_VALGRIND_ELBOW_START=1.5707963267948966
PYTHONMALLOC=malloc valgrind --xml=yes --xml-file="$work/python.xml" --leak-check=no \
    --num-callers=40 .venv/bin/python -m pytest tests/python/test_robustness.py -q \
    -p no:cacheprovider "${selection[@]}"
.venv/bin/python - "$work/python.xml" <<'PY'
import sys
import xml.etree.ElementTree as ET

errors = ET.parse(sys.argv[1]).getroot().findall("error")
def in_fmu(error):
    return any((frame.findtext("obj") or "").endswith("ActiveArm.so")
               for frame in error.iter("frame"))
ours = [e for e in errors if in_fmu(e)]
outside = {}
for e in errors:
    if not in_fmu(e):
        kind = e.findtext("kind")
        outside[kind] = outside.get(kind, 0) + 1
for e in ours:
    print("valgrind: error in the FMU:", e.findtext("kind"), e.findtext("what") or
          e.find("xwhat").findtext("text"), file=sys.stderr)
    for frame in list(e.iter("frame"))[:12]:
        print("    ", frame.findtext("fn"), frame.findtext("obj"), frame.findtext("line") or "",
              file=sys.stderr)
# Invalid reads/writes outside the FMU are shown, to be judged by a human.
for e in errors:
    if not in_fmu(e) and e.findtext("kind").startswith("Invalid"):
        top = [f"{f.findtext('fn')} ({(f.findtext('obj') or '').rsplit('/', 1)[-1]})"
               for f in list(e.iter("frame"))[:4]]
        print("valgrind: outside the FMU:", e.findtext("kind"), " <- ".join(top))
print(f"valgrind: fmpy run: {len(ours)} errors with a frame in ActiveArm.so; "
      f"{len(errors) - len(ours)} contexts outside the FMU (CPython/numpy): {outside}")
sys.exit(1 if ours else 0)
PY
