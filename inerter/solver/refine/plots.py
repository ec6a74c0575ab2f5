"""Refine plots: held-out error per run before and after, and the per-channel table (Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def write_plots(report: dict, folder: Path) -> list:
    """``refine_errors.png`` (held-out error per run, before/after) and ``refine_channels.png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    runs = list(report["held_out_before_runs"])
    x = np.arange(len(runs))
    fig, ax = plt.subplots(figsize=(max(6, 0.5 * len(runs)), 4))
    ax.bar(x - 0.2, [report["held_out_before_runs"][r] for r in runs], 0.4, label="declared model")
    ax.bar(
        x + 0.2,
        [report["held_out_after_runs"].get(r, np.nan) for r in runs],
        0.4,
        label="refined: " + (", ".join(report["effects_added"]) or "nothing added"),
    )
    ax.set_xticks(x, runs, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("held-out error [%] (eq. 5.11/5.12)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = folder / "refine_errors.png"
    fig.savefig(p, dpi=80)
    plt.close(fig)
    files.append(str(p))
    rows = list(report["table_before"])
    fig, ax = plt.subplots(figsize=(7, 4))
    y = np.arange(len(rows))
    ax.barh(y - 0.2, [np.mean(list(report["table_before"][r].values())) for r in rows], 0.4, label="before")
    ax.barh(y + 0.2, [np.mean(list(report["table_after"][r].values())) for r in rows], 0.4, label="after")
    ax.set_yticks(y, rows, fontsize=8)
    ax.set_xlabel("in-sample error [%]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = folder / "refine_channels.png"
    fig.savefig(p, dpi=80)
    plt.close(fig)
    files.append(str(p))
    return files
