"""A study's results on disk: one Parquet part per finished task under
`OUTPUT/parts/` (so a rerun skips the runs they hold), consolidated into
`OUTPUT/runs.parquet` (one row per run: design, settings, metrics, status)
and `OUTPUT/histories.parquet` (long format: run_id, time, variables)."""

import json
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .config import StudyError

MANIFEST = "study.json"


class ResultStore:
    def __init__(self, directory, study, design):
        self.directory = Path(directory)
        self.parts = self.directory / "parts"
        self.histories = self.directory / "history_parts"
        self.study = study
        self.design = design
        self.directory.mkdir(parents=True, exist_ok=True)
        self.parts.mkdir(exist_ok=True)
        self.histories.mkdir(exist_ok=True)
        manifest = self.directory / MANIFEST
        signature = study.signature()
        if manifest.exists():
            known = json.loads(manifest.read_text())
            if known.get("signature") != signature:
                raise StudyError(
                    f"{self.directory} holds results of another version of the study "
                    f"(signature {known.get('signature')}, now {signature}): use a new "
                    "--output directory, or delete this one to start over")
        else:
            manifest.write_text(json.dumps({"name": study.name, "signature": signature,
                                            "runs": len(design), "seed": study.seed},
                                           indent=2))

    def finished(self):
        """Run ids with a recorded result (ok or failed)."""
        done = set()
        for part in sorted(self.parts.glob("*.parquet")):
            done.update(pq.read_table(part, columns=["run_id"]).column("run_id").to_pylist())
        return done

    def write(self, results):
        """Records one task's results (a part file, written atomically)."""
        rows = []
        histories = []
        for r in results:
            row = {"run_id": r["run_id"], "status": r["status"], "error": r["error"],
                   "wall_s": r["wall_s"], "compute_s": r["compute_s"],
                   "instances": r["instances"]}
            row.update({f"design.{k}": v for k, v in r["design"].items()})
            row.update({f"metric.{k}": v for k, v in r["metrics"].items()})
            rows.append(row)
            if r["history"]:
                frame = pd.DataFrame(r["history"])
                frame.insert(0, "run_id", r["run_id"])
                histories.append(frame)
        first = min(r["run_id"] for r in results)
        self._write(self.parts / f"part-{first:07d}.parquet", pd.DataFrame(rows))
        if histories:
            self._write(self.histories / f"part-{first:07d}.parquet",
                        pd.concat(histories, ignore_index=True))

    @staticmethod
    def _write(path, frame):
        temporary = path.with_suffix(".tmp")
        pq.write_table(pa.Table.from_pandas(frame, preserve_index=False), temporary)
        temporary.replace(path)

    def consolidate(self):
        """runs.parquet (and histories.parquet) from the parts, by run id;
        returns the runs as a DataFrame."""
        parts = sorted(self.parts.glob("*.parquet"))
        if not parts:
            raise StudyError(f"{self.directory}: no results")
        runs = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True)
        runs = runs.sort_values("run_id").reset_index(drop=True)
        pq.write_table(pa.Table.from_pandas(runs, preserve_index=False),
                       self.directory / "runs.parquet")
        history_parts = sorted(self.histories.glob("*.parquet"))
        if history_parts:
            histories = pd.concat([pd.read_parquet(p) for p in history_parts],
                                  ignore_index=True).sort_values(["run_id", "time"])
            pq.write_table(pa.Table.from_pandas(histories, preserve_index=False),
                           self.directory / "histories.parquet")
        return runs
