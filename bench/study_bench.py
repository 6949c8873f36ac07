"""Benchmark of population studies on Dask (issue 13; not a test): runs per
second on this machine with 1 and 2 local workers, the overhead per run
against the FMU's own compute, and the scaling from 1 to 2 workers.
`.venv/bin/python bench/study_bench.py [RUNS]` (default 48 runs of the
example study's 2.5 s braking, a local cluster started once per worker
count and not timed)."""

import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from study import config  # noqa: E402
from study.__main__ import run_study  # noqa: E402
from study.cluster import connect  # noqa: E402

EXAMPLE = ROOT / "examples" / "braking_population" / "study.toml"


def measure(workers, runs):
    study = config.load(EXAMPLE)
    study.design, study.grid = "random", []
    study.sampled = [f for f in study.sampled] + [
        config.Factor(name="body.preset", values=[2, 3, 4]),
        config.Factor(name="occupant", levels={"relaxed": {"cocontraction": 0.0},
                                               "braced": {"cocontraction": 0.3}})]
    study.samples = runs
    study.group_by = []
    study.raw = {**study.raw, "bench": [workers, runs]}
    output = Path(tempfile.mkdtemp(prefix="study-bench-"))
    try:
        started = time.perf_counter()
        with connect(workers=workers) as client:
            startup = time.perf_counter() - started
            # A warm-up run per worker (FMU extraction, first instance).
            warm = tempfile.mkdtemp(prefix="study-warm-")
            warm_study = config.load(EXAMPLE)
            warm_study.samples, warm_study.grid, warm_study.design = workers, [], "random"
            warm_study.sampled = study.sampled
            warm_study.raw = {**study.raw, "warm": True}
            run_study(warm_study, warm, progress=False, client=client, chunk_size=1)
            shutil.rmtree(warm, ignore_errors=True)
            frame, info = run_study(study, output, progress=False, client=client)
    finally:
        shutil.rmtree(output, ignore_errors=True)
    ok = frame[frame["status"] == "ok"]
    compute = ok["compute_s"].sum()
    in_task = ok["wall_s"].sum()
    return {"workers": workers, "runs": len(frame), "failed": int((frame["status"] != "ok").sum()),
            "wall": info["wall_s"], "startup": startup, "rate": len(frame) / info["wall_s"],
            "compute_per_run": compute / len(ok), "task_overhead": in_task / compute - 1.0,
            "overhead": workers * info["wall_s"] / compute - 1.0}


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 48
    results = [measure(w, runs) for w in (1, 2)]
    print(f"== population study on Dask: {runs} runs of 2.5 s simulated (1 ms steps)")
    for r in results:
        print(f"  {r['workers']} worker(s): {r['rate']:.2f} runs/s ({r['wall']:.1f} s, "
              f"cluster start {r['startup']:.1f} s, {r['failed']} failed); FMU compute "
              f"{1e3 * r['compute_per_run']:.0f} ms per run (initialization and steps); overhead "
              f"per run against it: {100 * r['overhead']:.1f} % in all (workers × wall / "
              f"compute − 1), {100 * r['task_overhead']:.1f} % of it inside the tasks "
              "(fmpy's calls per step, the pulse, recording, reset)")
    print(f"  scaling 1 → 2 workers: {results[1]['rate'] / results[0]['rate']:.2f}× "
          "(aim ≥ 1.8×); overhead aim ≤ 10 %")


if __name__ == "__main__":
    main()
