"""Validation plots: measured vs simulated FRF magnitude and phase per run (matplotlib Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.solver.validation.compare import SCORED

_CORNERS = ((0, "FL"), (2, "RL"))


def write_plots(runs: list, folder: Path) -> list:
    """One PNG per run: rows = scored channels, columns = magnitude and phase; FL and RL corners."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    for r in runs:
        fig, axes = plt.subplots(len(SCORED), 2, figsize=(10, 2.4 * len(SCORED)), sharex=True)
        for row, (q, label) in enumerate(SCORED.items()):
            for i, cn in _CORNERS:
                for src, style in ((r.measured, "-"), (r.simulated, "--")):
                    h = src[q][i]
                    kind = "measured" if src is r.measured else "model"
                    axes[row, 0].loglog(r.freq, np.abs(h), style, label=f"{cn} {kind}")
                    axes[row, 1].semilogx(r.freq, np.degrees(np.angle(h)), style)
            axes[row, 0].set_ylabel(f"|{label}|")
            axes[row, 1].set_ylabel("phase [deg]")
        axes[0, 0].legend(fontsize=7)
        axes[-1, 0].set_xlabel("frequency [Hz]")
        axes[-1, 1].set_xlabel("frequency [Hz]")
        fig.suptitle(f"{r.run_id} ({r.setup}, {r.mode}, {r.amplitude * 1e3:g} mm)")
        fig.tight_layout()
        p = folder / f"validate_{r.run_id}.png"
        fig.savefig(p, dpi=80)
        plt.close(fig)
        files.append(str(p))
    return files
