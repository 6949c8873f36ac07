"""The end of a study: a summary table per group (runs, failures, each
metric's mean, SD, min and max), the elbow angle's corridors over time per
group (mean ± SD and min–max), and the sensitivity of each metric to each
numeric factor (Spearman's rank correlation). Written to OUTPUT/summary.md,
corridors.png and sensitivity.png."""

from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import spearmanr


def _group_labels(runs, group_by, names=None):
    """Each run's group, e.g. "body.preset female_5th, occupant braced"
    (Enumeration values by their item names, from `names`)."""
    if not group_by:
        return pd.Series("all runs", index=runs.index)
    names = names or {}

    def label(value, factor):
        return str(names.get(factor, {}).get(value, value))
    parts = [runs[f"design.{g}"].map(lambda v, g=g: f"{g} {label(v, g)}") for g in group_by]
    return pd.concat(parts, axis=1).agg(", ".join, axis=1)


def table(runs, group_by, names=None):
    """Per group: runs, failures and each metric's mean ± SD (min … max)
    over its ok runs."""
    labels = _group_labels(runs, group_by, names)
    metrics = [c for c in runs.columns if c.startswith("metric.")]
    rows = []
    for label, group in runs.groupby(labels, sort=True):
        ok = group[group["status"] == "ok"]
        row = {"group": label, "runs": len(group), "failed": int((group["status"] != "ok").sum())}
        for m in metrics:
            values = ok[m].dropna()
            missing = len(ok) - len(values)
            if values.empty:
                text = "–"
            else:
                sd = values.std(ddof=1) if len(values) > 1 else 0.0
                text = (f"{values.mean():.3g} ± {sd:.2g} "
                        f"({values.min():.3g} … {values.max():.3g})")
            if missing:
                text += f", {missing} NaN"
            row[m[len("metric."):]] = text
        rows.append(row)
    return pd.DataFrame(rows)


def sensitivity(runs):
    """Spearman's ρ of each metric with each numeric design factor (ok
    runs): a metric × factor table."""
    ok = runs[runs["status"] == "ok"]
    factors = [c for c in ok.columns if c.startswith("design.")
               and pd.api.types.is_numeric_dtype(ok[c]) and ok[c].nunique() > 1]
    metrics = [c for c in ok.columns if c.startswith("metric.") and ok[c].nunique() > 1]
    result = pd.DataFrame(index=[m[len("metric."):] for m in metrics],
                          columns=[f[len("design."):] for f in factors], dtype=float)
    for m in metrics:
        for f in factors:
            valid = ok[[m, f]].dropna()
            if len(valid) > 2:
                result.loc[m[len("metric."):], f[len("design."):]] = spearmanr(
                    valid[f], valid[m]).statistic
    return result


def corridors(histories, runs, group_by, names=None, variable="elbow.angle"):
    """Per group: (time, mean, sd, min, max) of `variable` over its ok runs."""
    labels = _group_labels(runs, group_by, names)
    ok = runs[runs["status"] == "ok"]
    result = {}
    for label in sorted(labels[ok.index].unique()):
        ids = ok.loc[labels[ok.index] == label, "run_id"]
        group = histories[histories["run_id"].isin(ids)]
        pivot = group.pivot(index="time", columns="run_id", values=variable)
        result[label] = (pivot.index.to_numpy(), pivot.mean(axis=1).to_numpy(),
                         pivot.std(axis=1, ddof=0).to_numpy(), pivot.min(axis=1).to_numpy(),
                         pivot.max(axis=1).to_numpy())
    return result


def _plots(output, study, runs, bands, rho):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    if bands:
        columns = 2 if len(bands) > 1 else 1
        rows = -(-len(bands) // columns)
        fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 2.6 * rows),
                                 sharex=True, sharey=True, squeeze=False)
        for k, (label, (t, mean, sd, low, high)) in enumerate(bands.items()):
            ax = axes[k // columns][k % columns]
            ax.fill_between(t, low, high, color="C0", alpha=0.2, lw=0, label="min–max")
            ax.fill_between(t, mean - sd, mean + sd, color="C0", alpha=0.45, lw=0,
                            label="mean ± SD")
            ax.plot(t, mean, color="C0", lw=1.2, label="mean")
            ax.set_title(label, fontsize=8)
            ax.grid(alpha=0.3)
        for ax in axes[-1]:
            ax.set_xlabel("time (s)")
        for row in axes:
            row[0].set_ylabel("elbow.angle (rad)")
        for k in range(len(bands), rows * columns):
            axes[k // columns][k % columns].set_visible(False)
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"{study.name}: corridors of the elbow angle", fontsize=10)
        fig.tight_layout()
        fig.savefig(output / "corridors.png", dpi=110)
        plt.close(fig)
    if rho.size:
        fig, ax = plt.subplots(figsize=(8, 0.6 + 0.5 * len(rho.index) * max(1, len(rho.columns)) / 2))
        rho.T.plot.barh(ax=ax)
        ax.axvline(0.0, color="k", lw=0.5)
        ax.set_xlim(-1, 1)
        ax.set_xlabel("Spearman's ρ (metric vs factor)")
        ax.set_title(f"{study.name}: sensitivity")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(output / "sensitivity.png", dpi=120)
        plt.close(fig)


def write(study, output, runs, names=None, plots=True):
    """Writes summary.md (and the plots); returns its text. `names` maps an
    Enumeration factor's values to its item names."""
    output = Path(output)
    groups = table(runs, study.group_by, names)
    rho = sensitivity(runs)
    failed = runs[runs["status"] != "ok"]
    lines = [f"# Study {study.name}", "",
             f"{len(runs)} runs ({len(failed)} failed), design {study.design}, seed "
             f"{study.seed}; results: runs.parquet"
             + (", histories.parquet" if study.history else ""), "",
             "## Per group", "",
             "Each metric: mean ± SD (min … max) over the group's finished runs.", "",
             groups.to_markdown(index=False), ""]
    if rho.size:
        lines += ["## Sensitivity (Spearman's ρ, metric vs factor)", "",
                  rho.to_markdown(floatfmt=".3f"), ""]
    if len(failed):
        lines += ["## Failed runs", ""]
        lines += [f"- run {r.run_id}: {r.error}" for r in failed.itertuples()][:50]
        lines.append("")
    bands = {}
    histories_path = output / "histories.parquet"
    if "elbow.angle" in study.history and histories_path.exists():
        bands = corridors(pd.read_parquet(histories_path), runs, study.group_by, names)
        if plots:
            lines += ["## Corridors", "", "![corridors](corridors.png)", ""]
    if plots:
        _plots(output, study, runs, bands, rho)
        if rho.size:
            lines += ["![sensitivity](sensitivity.png)", ""]
    text = "\n".join(lines)
    (output / "summary.md").write_text(text)
    return text
