"""``inerter design``: corner weights, spring rates and ball-screw inertance (chapter 4)."""

from __future__ import annotations

from typing import Optional

import typer

from cli.common import JSON, print_table, run
from inerter.config.units import to_si
from inerter.errors import InputError

app = typer.Typer(help="Design calculations of chapter 4: weights, springs, ball-screw inerter.",
                  no_args_is_help=True)


def _num(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _list(text: str, unit: str, field: str) -> list[float]:
    items = [s.strip() for s in text.split(",") if s.strip()]
    if not items:
        raise InputError("empty list", field=field, expected=f"comma-separated values in {unit}")
    return [to_si(_num(s), unit, field=field) for s in items]


@app.command("weights")
def weights(
    corner_weights: str = typer.Option(..., "--corner-weights",
                                       help="FL,FR,RL,RR corner weights [kg], e.g. 97.7,95.7,168,173."),
    wheelbase: Optional[str] = typer.Option(None, "--wheelbase", help="Wheelbase [m] (gives a and b)."),
    json_: bool = JSON,
) -> None:
    """Total mass and front / cross / left weight distributions, CoG to axles (eq. 4.1-4.6)."""
    from inerter.design.weights import weight_distribution

    def body() -> dict:
        w = _list(corner_weights, "kg", "--corner-weights")
        if len(w) != 4:
            raise InputError(
                f"got {len(w)} values", field="--corner-weights", expected="4 values FL,FR,RL,RR"
            )
        wb = None if wheelbase is None else to_si(_num(wheelbase), "m", field="--wheelbase")
        if wb is not None and wb <= 0:
            raise InputError(f"value {wb:g} out of range", field="--wheelbase", expected="> 0 m")
        return weight_distribution(w, wb)

    def render(r: dict) -> None:
        print_table([[k, v] for k, v in r.items()], ["quantity", "value"], title="Weight distribution")

    run(body, json_=json_, render=render)


@app.command("springs")
def springs(
    corner_mass: str = typer.Option(..., "--corner-mass", help="Sprung mass of the corner [kg]."),
    installation_ratio: str = typer.Option("1.5,1.67,1.89", "--installation-ratio",
                                           help="Installation ratios (wheel / spring travel)."),
    frequency: Optional[str] = typer.Option(None, "--frequency",
                                            help="Ride frequencies [Hz] (default: Table 4-6's)."),
    json_: bool = JSON,
) -> None:
    """Ride frequency -> wheel rate -> spring rate in N/mm and lbf/in (Table 4-6)."""
    from inerter.design.springs import TABLE_4_6_FREQUENCIES, spring_table

    def body() -> dict:
        m = to_si(_num(corner_mass), "kg", field="--corner-mass")
        if m <= 0:
            raise InputError(f"value {m:g} out of range", field="--corner-mass", expected="> 0 kg")
        ir = _list(installation_ratio, "1", "--installation-ratio")
        f = TABLE_4_6_FREQUENCIES if frequency is None else _list(frequency, "Hz", "--frequency")
        if any(v <= 0 for v in ir) or any(v <= 0 for v in f):
            raise InputError("non-positive value", field="--installation-ratio/--frequency", expected="> 0")
        t = spring_table(m, f, ir)
        rows = []
        for i, fi in enumerate(t["frequency_hz"]):
            rows.append({"ride_frequency_hz": float(fi), "wheel_rate_n_mm": float(t["wheel_rate_n_mm"][i]),
                         "spring_rate_n_mm": [float(v) for v in t["spring_rate_n_mm"][i]],
                         "spring_rate_lbf_in": [float(v) for v in t["spring_rate_lbf_in"][i]]})
        return {"corner_mass_kg": m, "installation_ratio": ir, "rows": rows}

    def render(r: dict) -> None:
        ir = r["installation_ratio"]
        header = (["f [Hz]", "wheel [N/mm]"] + [f"IR {v:g} [N/mm]" for v in ir]
                  + [f"IR {v:g} [lbf/in]" for v in ir])
        rows = [[x["ride_frequency_hz"], x["wheel_rate_n_mm"], *x["spring_rate_n_mm"],
                 *x["spring_rate_lbf_in"]] for x in r["rows"]]
        print_table(rows, header, title=f"Spring rates for a {r['corner_mass_kg']:g} kg corner (Table 4-6)")

    run(body, json_=json_, render=render)


@app.command("inerter")
def inerter(
    inertia: str = typer.Option(..., "--inertia", help="Flywheel inertia, e.g. '1.26 kg*cm^2' [kg m^2]."),
    lead: str = typer.Option("16 mm", "--lead", help="Ball-screw lead [m], e.g. '16 mm'."),
    json_: bool = JSON,
) -> None:
    """Inertance of a ball-screw inerter, b = I (2 pi / l)^2 (eq. 3.6)."""
    from inerter.design.ballscrew import ballscrew_inertance

    def body() -> dict:
        inertias = _list(inertia, "kg*m^2", "--inertia")
        l = to_si(_num(lead), "m", field="--lead")
        if l <= 0 or any(i < 0 for i in inertias):
            raise InputError(
                "non-positive value", field="--lead/--inertia", expected="lead > 0, inertia >= 0"
            )
        return {"lead_m": l, "cases": [{"inertia_kg_m2": i, "inertance_kg": float(ballscrew_inertance(i, l))}
                                       for i in inertias]}

    def render(r: dict) -> None:
        print_table([[c["inertia_kg_m2"] * 1e4, c["inertance_kg"]] for c in r["cases"]],
                    ["I [kg cm^2]", "b [kg]"], title=f"Ball-screw inertance, lead {r['lead_m'] * 1e3:g} mm")

    run(body, json_=json_, render=render)
