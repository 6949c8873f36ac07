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
    def __init__(self, directory, study, design, pulses=None):
        self.directory = Path(directory)
        self.parts = self.directory / "parts"
        self.histories = self.directory / "history_parts"
        self.study = study
        self.design = design
        self.directory.mkdir(parents=True, exist_ok=True)
        self.parts.mkdir(exist_ok=True)
        self.histories.mkdir(exist_ok=True)
        manifest = self.directory / MANIFEST
        signature = study.signature(pulses)
        if manifest.exists():
            known = json.loads(manifest.read_text())
            if known.get("signature") != signature:
                raise StudyError(
                    f"{self.directory} holds results of another version of the study, "
                    f"its FMU or its pulses (signature {known.get('signature')}, now "
                    f"{signature}): use a new --output directory, or delete this one to "
                    "start over")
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
                   "instances": r["instances"], "worker": r.get("worker", "")}
            row.update({f"design.{k}": v for k, v in r["design"].items()})
            row.update({f"metric.{k}": v for k, v in r["metrics"].items()})
            rows.append(row)
            if r["history"]:
                frame = pd.DataFrame(r["history"])
                frame.insert(0, "run_id", r["run_id"])
                histories.append(frame)
        first = min(r["run_id"] for r in results)
        # Histories first: the runs' part is what marks them finished.
        if histories:
            self._write(self.histories / f"part-{first:07d}.parquet",
                        pd.concat(histories, ignore_index=True))
        self._write(self.parts / f"part-{first:07d}.parquet", pd.DataFrame(rows))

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
            # Only the recorded runs' histories, once each (a part left by
            # an interrupted task, or by another chunking, may repeat runs).
            histories = pd.concat([pd.read_parquet(p) for p in history_parts],
                                  ignore_index=True)
            ok = set(runs.loc[runs["status"] == "ok", "run_id"])
            histories = (histories[histories["run_id"].isin(ok)]
                         .drop_duplicates(["run_id", "time"], keep="last")
                         .sort_values(["run_id", "time"]))
            pq.write_table(pa.Table.from_pandas(histories, preserve_index=False),
                           self.directory / "histories.parquet")
        return runs
