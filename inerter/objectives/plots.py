"""Plots of the optimise and decide stages (matplotlib, Agg): fig. 7-15, 7-16, 7-17/18, 7-20/21."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.objectives.model import VALUE_NAMES

_COLOURS = {"conventional": "tab:blue", "inerter": "tab:red"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pareto_plots(results: dict, variables: dict, targets: list[int], folder: Path) -> list[str]:
    """3-D and 2-D Pareto fronts (true-model values) of every layout (fig. 7-15, 7-16)."""
    plt = _plt()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    names = [VALUE_NAMES[t] for t in targets]
    out = []
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for lay, res in results.items():
        F = res["pareto_F_true"][res["pareto_ok"]]
        ax.scatter(F[:, 0], F[:, 1], F[:, 2], s=12, color=_COLOURS.get(lay), label=lay)
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.set_zlabel(names[2])
    ax.legend()
    ax.set_title("Pareto fronts (true model)")
    p = folder / "pareto_3d.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(str(p))
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.2))
    for ax, (i, j) in zip(axs, [(0, 1), (0, 2), (1, 2)], strict=False):
        for lay, res in results.items():
            F = res["pareto_F_true"][res["pareto_ok"]]
            S = res["pareto_F_surrogate"][res["pareto_ok"]]
            ax.scatter(F[:, i], F[:, j], s=12, color=_COLOURS.get(lay), label=f"{lay} (true)")
            ax.scatter(
                S[:, i],
                S[:, j],
                s=12,
                facecolors="none",
                edgecolors=_COLOURS.get(lay),
                label=f"{lay} (surrogate)",
            )
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    p = folder / "pareto_2d.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(str(p))
    return out


def decision_plots(layouts: dict, folder: Path) -> list[str]:
    """Chosen points on the fronts, lap time per candidate, speed traces of the best (fig. 7-17..7-21).

    ``layouts[name]`` holds ``front_F`` (n, 3), ``cand_F`` (k, 3), ``lap_times`` (k,), ``best`` index,
    ``trace`` (s, v) of the best candidate or None, ``corner`` (s0, s1) window or None, ``names``,
    and optionally ``passes`` (per candidate its chain laps [s], None for a failed one).
    """
    plt = _plt()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.2))
    for lay, d in layouts.items():
        c = _COLOURS.get(lay)
        for ax, (i, j) in zip(axs, [(0, 1), (0, 2), (1, 2)], strict=False):
            ax.scatter(d["front_F"][:, i], d["front_F"][:, j], s=6, color=c, alpha=0.25)
            ax.scatter(d["cand_F"][:, i], d["cand_F"][:, j], s=40, color=c, edgecolors="k", label=lay)
            if d["best"] is not None:
                ax.scatter(*d["cand_F"][d["best"], [i, j]], s=160, marker="*", color=c, edgecolors="k")
            ax.set_xlabel(d["names"][i])
            ax.set_ylabel(d["names"][j])
    axs[0].legend()
    fig.tight_layout()
    p = folder / "decision_candidates.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(str(p))

    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.4
    for k, (lay, d) in enumerate(layouts.items()):
        idx = np.arange(1, len(d["lap_times"]) + 1)
        ax.bar(idx + (k - 0.5) * width, d["lap_times"], width, color=_COLOURS.get(lay), label=lay)
        # a chain's laps from both lanes: the gap between the ticks is the solver's path noise
        for i, laps in enumerate(d.get("passes") or []):
            t = [x for x in laps if x is not None]
            ax.scatter([idx[i] + (k - 0.5) * width] * len(t), t, marker="_", s=120, color="k",
                       label="each lane's lap" if k == 0 and i == 0 else None)
    ax.set_xticks(np.arange(1, max(len(d["lap_times"]) for d in layouts.values()) + 1))
    ax.set_xlabel("solution point")
    ax.set_ylabel("lap time [s]")
    finite = np.concatenate(
        [np.asarray(d["lap_times"], float) for d in layouts.values()]
        + [np.array([x for p in d.get("passes") or [] for x in p if x is not None], float)
           for d in layouts.values()]
    )
    finite = finite[np.isfinite(finite)]
    if finite.size:
        ax.set_ylim(
            finite.min() - 0.2 * max(np.ptp(finite), 0.05), finite.max() + 0.2 * max(np.ptp(finite), 0.05)
        )
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    p = folder / "decision_lap_times.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(str(p))

    traces = {lay: d for lay, d in layouts.items() if d.get("trace") is not None}
    if traces:
        fig, ax = plt.subplots(figsize=(8, 4))
        window = next((d["corner"] for d in traces.values() if d.get("corner") is not None), None)
        for lay, d in traces.items():
            s, v = d["trace"]
            sel = np.ones_like(s, bool) if window is None else (s >= window[0]) & (s <= window[1])
            ax.plot(s[sel], 3.6 * v[sel], color=_COLOURS.get(lay), label=f"{lay} best")
        ax.set_xlabel("distance [m]")
        ax.set_ylabel("speed [km/h]")
        ax.grid(alpha=0.3)
        ax.legend()
        ax.set_title("speed trace at the most telling corner" if window is not None else "speed trace")
        p = folder / "decision_speed_trace.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        out.append(str(p))
    return out
