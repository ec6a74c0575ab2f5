"""Plots of ``inerter estimate --plots DIR`` (matplotlib, Agg): measured vs fitted dynamic
stiffness (magnitude and phase) per setup and axle, tyre stiffness vs deflection and damping
vs deflection rate with the fit, and the coherence of the main channels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.model.networks import parse_network
from inerter.solver.estimation.tyre_fit import describing_exponential

AXLE_CORNERS = {"front": (0, 1), "rear": (2, 3)}


def write_plots(result, outdir: Path) -> list[str]:
    """Write the PNGs; returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    rep = result.report
    for sid, info in rep["setups"].items():
        runs = [f for f in result.frfs if f.setup == sid]
        if not runs or any(info["values"].get(ax) is None for ax in ("front", "rear")):
            continue
        net = parse_network(info["network"])
        fig, axs = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        for j, axle in enumerate(("front", "rear")):
            vals = info["values"][axle]
            for fr in runs:
                for i in AXLE_CORNERS[axle]:
                    k = fr.derived["k_wheel"][i]
                    axs[0, j].loglog(fr.freq, np.abs(k), ".", ms=2, alpha=0.5)
                    axs[1, j].semilogx(fr.freq, np.degrees(np.angle(k)), ".", ms=2, alpha=0.5)
            f = np.geomspace(runs[0].freq[0], runs[0].freq[-1], 300)
            km = net.dynamic_stiffness(2 * np.pi * f, vals)
            axs[0, j].loglog(f, np.abs(km), "k-", lw=1.5, label="fitted")
            axs[1, j].semilogx(f, np.degrees(np.angle(km)), "k-", lw=1.5)
            axs[0, j].set_title(f"{sid} {axle}: wheel dynamic stiffness (eq. 4.13)")
            axs[0, j].set_ylabel("|K| [N/m]")
            axs[1, j].set_ylabel("phase [deg]")
            axs[1, j].set_xlabel("frequency [Hz]")
            axs[0, j].legend()
        fig.tight_layout()
        p = outdir / f"dynamic_stiffness_{sid}.png"
        fig.savefig(p, dpi=90)
        plt.close(fig)
        files.append(str(p))
    fig, axs = plt.subplots(2, 2, figsize=(11, 7))
    for j, axle in enumerate(("front", "rear")):
        d = result.tyre_data[axle]
        tyre = next(
            (c.corners["FL" if axle == "front" else "RL"].tyre for c in result.cars.values() if c), None
        )
        axs[0, j].plot(
            d["deflection_amplitude"] * 1e3, d["k_t"], ".", ms=2, alpha=0.5, label="measured (eq. 4.18)"
        )
        axs[1, j].plot(d["rate_amplitude"], d["c_t"], ".", ms=2, alpha=0.5, label="measured (eq. 4.19)")
        if tyre is not None and d["k_t"].size:
            x = np.linspace(max(d["deflection_amplitude"].min(), 1e-6), d["deflection_amplitude"].max(), 200)
            v = np.linspace(max(d["rate_amplitude"].min(), 1e-6), d["rate_amplitude"].max(), 200)
            p_ = tyre.params
            if tyre.model == "linear":
                kf, cf = np.full_like(x, p_["k_t"]), np.full_like(v, p_["c_t"])
            else:
                kf = describing_exponential(x, p_["k_t0"], p_["a"], p_["b"])
                cf = describing_exponential(v, p_["c_t0"], p_["d"], p_["n"])
            axs[0, j].plot(x * 1e3, kf, "k-", label=f"{tyre.model} fit")
            axs[1, j].plot(v, cf, "k-", label=f"{tyre.model} fit")
        axs[0, j].set_title(f"{axle} tyre stiffness vs deflection amplitude")
        axs[0, j].set_xlabel("deflection amplitude [mm]")
        axs[0, j].set_ylabel("k_t [N/m]")
        axs[1, j].set_xlabel("deflection rate amplitude [m/s]")
        axs[1, j].set_ylabel("c_t [N s/m]")
        axs[0, j].legend()
    fig.tight_layout()
    p = outdir / "tyre.png"
    fig.savefig(p, dpi=90)
    plt.close(fig)
    files.append(str(p))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for fr in result.frfs[:6]:
        for q in ("susp_force", "rel_acc", "strut_disp", "pad_load"):
            ax.semilogx(
                fr.freq,
                fr.coherence[q][0],
                lw=0.8,
                label=f"{fr.run_id} {q}" if fr is result.frfs[0] else None,
            )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("coherence FL [-]")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7)
    fig.tight_layout()
    p = outdir / "coherence.png"
    fig.savefig(p, dpi=90)
    plt.close(fig)
    files.append(str(p))
    return files
