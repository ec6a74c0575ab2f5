"""``inerter sdof``: the chapter-3 SDOF inerter study."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cli.common import FORCE, JSON, PLOTS, check_output, plots_dir, print_table, run, to_json
from inerter.config.units import to_si
from inerter.errors import InputError


def sdof(
    mass: str = typer.Option(..., "--mass", help="Mass M [kg] (number or unit string)."),
    stiffness: str = typer.Option(..., "--stiffness", help="Spring k [N/m], e.g. 20000 or '20 N/mm'."),
    damping: str = typer.Option(..., "--damping", help="Damper c [N s/m]."),
    inertance: str = typer.Option(
        "0", "--inertance", help="Comma-separated inertances b [kg], e.g. 0,60,120."
    ),
    x0: str = typer.Option("0.2", "--x0", help="Initial displacement [m] for the transient (Table 3-3)."),
    v0: str = typer.Option("0", "--v0", help="Initial velocity [m/s] for the transient."),
    f_max: float = typer.Option(20.0, "--f-max", help="Upper frequency of the FRF curves [Hz]."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write an inerter-sdof/1 artefact."),
    json_: bool = JSON, plots: Optional[Path] = PLOTS, force: bool = FORCE,
) -> None:
    """Natural frequency, damping ratio, settling time, absorption frequency and FRF/transient
    curves of a mass on a spring, damper and inerter (thesis eq. 3.21-3.34)."""
    from inerter.design.sdof import study

    if output is not None:
        check_output(output, force)

    def body() -> dict:
        M = to_si(_num(mass), "kg", field="--mass")
        k = to_si(_num(stiffness), "N/m", field="--stiffness")
        c = to_si(_num(damping), "N*s/m", field="--damping")
        bs = [to_si(_num(s), "kg", field="--inertance") for s in inertance.split(",") if s.strip()]
        for name, val in (("--mass", M), ("--stiffness", k)):
            if val <= 0:
                raise InputError(f"value {val:g} out of range", field=name, expected="> 0")
        if c < 0 or any(b < 0 for b in bs):
            raise InputError("negative value", field="--damping/--inertance", expected=">= 0")
        if not bs:
            raise InputError("empty list", field="--inertance", expected="comma-separated inertances [kg]")
        res = study(M, k, c, bs, x0=to_si(_num(x0), "m", field="--x0"),
                    v0=to_si(_num(v0), "m/s", field="--v0"), f_max=f_max)
        report = {"inputs": res["inputs"], "cases": res["cases"]}
        if output is not None:
            _write(output, res, report, force)
            report["output"] = str(output)
        if plots is not None:
            report["plots"] = _plot(plots_dir(plots), res)
        return report

    def render(rep: dict) -> None:
        rows = [[c["inertance_kg"], c["natural_frequency_rad_s"], c["damping_ratio"], c["settling_time_s"],
                 c["absorption_frequency_rad_s"], c["high_frequency_transmissibility"]] for c in rep["cases"]]
        print_table(rows, ["b [kg]", "w_n [rad/s]", "xi [-]", "tau_s [s]", "w_abs [rad/s]", "b/(M+b)"],
                    title="SDOF with inerter (eq. 3.25, 3.26, 3.34)")

    run(body, json_=json_, render=render)


def _num(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _write(path: Path, res: dict, report: dict, force: bool) -> None:
    from inerter.artefact import write_artefact, write_tree

    def fill(h5):
        h5.attrs["summary"] = to_json(report)
        write_tree(h5.create_group("curves"), res["curves"])

    write_artefact(path, "inerter-sdof/1", fill, force=force)


def _plot(folder: Path, res: dict) -> list[str]:
    import matplotlib.pyplot as plt
    import numpy as np

    cur = res["curves"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for b, G in zip(cur["inertance_kg"], cur["transmissibility"], strict=True):
        ax1.semilogy(cur["frequency_hz"], np.abs(G), label=f"b = {b:g} kg")
        ax2.plot(cur["frequency_hz"], np.degrees(np.unwrap(np.angle(G))))
    ax1.set_ylabel("|X/Z| [-]")
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [Hz]")
    ax1.legend()
    ax1.grid(True, which="both", alpha=0.3)
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    p1 = folder / "sdof_frf.png"
    fig.savefig(p1, dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    for b, x in zip(cur["inertance_kg"], cur["displacement_m"], strict=True):
        ax.plot(cur["time_s"], x, label=f"b = {b:g} kg")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("x [m]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    p2 = folder / "sdof_transient.png"
    fig.savefig(p2, dpi=110)
    plt.close(fig)
    return [str(p1), str(p2)]
