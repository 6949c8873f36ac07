"""Runs a population study: `python -m study STUDY.toml [--scheduler
tcp://host:port] [--workers N] [--output DIR]` (or `bash scripts/study.sh`,
which also sets up the environment and builds the FMU). See
study/README.md."""

import argparse
import contextlib
import sys
import time
from pathlib import Path

import numpy as np
from dask.distributed import as_completed
from tqdm import tqdm

from . import config, design, runner, summary
from .cluster import connect
from .results import ResultStore


def _pulses(study, runs):
    """The pulse tables the runs use, read here and sent with the tasks."""
    files = set()
    for point in runs:
        _, _, pulse = design.settings(study, point)
        if pulse is not None:
            files.add(pulse["file"])
    tables = {}
    for name in sorted(files):
        path = config.resolve(name)
        try:
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except OSError as error:
            raise config.StudyError(f"pulse {name}: {error}") from error
        tables[name] = (data[:, 0].tolist(), data[:, 1].tolist())
    return tables


def enumeration_names(fmu):
    """Enumeration variable -> {value: item name}, from the FMU's model
    description (for readable group labels)."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu))
    types = {t.name: {int(i.value): i.name for i in t.items} for t in md.typeDefinitions}
    return {v.name: types[v.declaredType.name] for v in md.modelVariables
            if v.type == "Enumeration" and v.declaredType is not None}


def _chunks(items, size):
    return [items[k:k + size] for k in range(0, len(items), size)]


def run_study(study, output, scheduler=None, workers=2, chunk_size=None, progress=True,
              client=None, timeout=None):
    """Runs the study's unfinished runs (on `client` if given, else on the
    scheduler at `scheduler` or a local cluster of `workers`); returns (runs
    DataFrame, summary of this invocation: runs done, failures, wall time).
    `timeout` (s) bounds the wait for the tasks (TimeoutError beyond)."""
    points = design.runs(study)
    pulses = _pulses(study, points)
    store = ResultStore(output, study, points, pulses)
    done = store.finished()
    todo = [(k, p, design.settings(study, p)) for k, p in enumerate(points) if k not in done]
    spec = {"stop_time": study.stop_time, "step": study.step, "metrics": study.metrics,
            "history": study.history, "history_interval": study.history_interval,
            "pulses": pulses}
    if not study.fmu.exists():
        raise config.StudyError(f"{study.fmu}: no FMU (build it with bash scripts/package.sh)")
    fmu_bytes = study.fmu.read_bytes()
    started = time.perf_counter()
    failures = 0
    if todo:
        with contextlib.nullcontext(client) if client else connect(scheduler,
                                                                    workers) as client:
            slots = max(1, sum(client.nthreads().values()))
            size = chunk_size or max(1, min(25, -(-len(todo) // (4 * slots))))
            shared = client.scatter(fmu_bytes, broadcast=True)
            chunks = _chunks(todo, size)
            futures = {client.submit(runner.task, shared, spec, chunk, pure=False): chunk
                       for chunk in chunks}
            bar = tqdm(total=len(todo), unit="run", disable=not progress,
                       desc=f"{study.name} ({len(done)} done before)" if done else study.name)
            for future in as_completed(futures, timeout=timeout):
                try:
                    results = future.result()
                except Exception as error:  # noqa: BLE001 - a lost worker, say
                    results = runner.failed(futures[future], f"the task failed: {error!r}")
                store.write(results)
                failures += sum(r["status"] != "ok" for r in results)
                bar.update(len(results))
                bar.set_postfix(failed=failures)
            bar.close()
    runs = store.consolidate()
    return runs, {"ran": len(todo), "skipped": len(done), "failed": failures,
                  "wall_s": time.perf_counter() - started}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m study", description=__doc__)
    parser.add_argument("study", help="the study's TOML file")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler "
                        "(tcp://host:port); default: a local cluster")
    parser.add_argument("--workers", type=int, default=2,
                        help="worker processes of the local cluster (default 2)")
    parser.add_argument("--output", help="results directory (default "
                        "results/studies/NAME)")
    parser.add_argument("--fmu", help="the FMU (default target/fmu/ActiveArm.fmu)")
    parser.add_argument("--chunk-size", type=int, help="runs per task")
    parser.add_argument("--no-plots", action="store_true", help="skip the plots")
    args = parser.parse_args(argv)
    try:
        study = config.load(args.study, fmu=args.fmu)
        output = Path(args.output) if args.output else (
            config.ROOT / "results" / "studies" / study.name)
        runs, info = run_study(study, output, args.scheduler, args.workers, args.chunk_size)
        report = summary.write(study, output, runs, enumeration_names(study.fmu),
                               plots=not args.no_plots)
    except config.StudyError as error:
        print(f"study: {error}", file=sys.stderr)
        return 2
    print(f"\n{info['ran']} runs in {info['wall_s']:.1f} s ({info['skipped']} finished "
          f"before, {info['failed']} failed now); results in {output}")
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
