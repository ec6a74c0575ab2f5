"""Validate a parameter set against rig runs: simulate, process like the measurement, score.

For every run: the model car of the run's setup is driven by the measured post
displacements (:func:`.simulate.simulate_run`), the simulated channels go through the same
whole-record FRF estimator as the measured ones (:func:`inerter.solver.estimation.run_frfs`,
same grid, same reference), and each channel is scored per corner by eq. (5.11)/(5.12)
(:mod:`.metrics`) over the whole grid and over a chosen band (Table 5-22 uses 0.5-20 Hz).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from inerter.errors import InputError
from inerter.parameters.params_file import ParamsFile
from inerter.progress import progress
from inerter.rig.format import CORNERS, RigRun, RigSession
from inerter.solver.estimation.config import BANDS
from inerter.solver.estimation.run_frfs import run_frfs
from inerter.solver.estimation.static import G
from inerter.solver.validation.metrics import CHANNEL_METRIC, channel_error
from inerter.solver.validation.simulate import simulate_run, split_installation_spring

#: channels scored, in table order, with their Table 5-21 row labels
SCORED = {"body_acc": "Body Acc", "pad_load": "CPL", "hub_acc": "Hub Acc", "strut_disp": "Strut Disp"}
AXLE_ROWS = {"front": (0, 1), "rear": (2, 3)}
DEFAULT_BAND = (0.5, 20.0)  # Table 5-22


@dataclass
class RunComparison:
    """Measured and simulated FRFs of one run and their errors."""

    run_id: str
    setup: str
    mode: str
    amplitude: float
    freq: np.ndarray
    measured: dict  # channel -> complex (4, m)
    simulated: dict
    errors: dict  # channel -> {"full": (4,), "band": (4,)}
    lift_off: np.ndarray  # (4,) model lift-off fraction

    def residual(self, channel: str) -> np.ndarray:
        return self.simulated[channel] - self.measured[channel]


@dataclass
class ValidationResult:
    report: dict
    runs: list = field(default_factory=list)


def score(meas, sim, freq, x_input, static_load, band) -> dict:
    """Errors per scored channel: ``{channel: {"full": (4,), "band": (4,)}}`` [%]."""
    mask = (freq >= band[0]) & (freq <= band[1])
    kw = {
        "h_pad_acc": meas["pad_acc"],
        "h_act": meas["actuator_disp"],
        "x_input": x_input,
        "static_load": static_load,
    }
    return {
        q: {
            "full": channel_error(q, meas[q], sim[q], None, **kw),
            "band": channel_error(q, meas[q], sim[q], mask, **kw),
        }
        for q in SCORED
    }


def table(runs: list, which: str = "full") -> dict:
    """Table 5-21 layout: row label -> run id -> axle-mean error [%]."""
    out = {}
    for q, label in SCORED.items():
        for axle, idx in AXLE_ROWS.items():
            out[f"{axle.capitalize()} {label}"] = {
                r.run_id: float(np.nanmean(r.errors[q][which][list(idx)])) for r in runs
            }
    return out


def overall(runs: list, which: str = "full", channels=None) -> float:
    """Mean error over runs, channels and corners [%] (``channels``: default all scored)."""
    qs = channels or list(SCORED)
    vals = [r.errors[q][which] for r in runs for q in qs]
    return float(np.nanmean(np.concatenate(vals))) if vals else float("nan")


#: effects that live outside the corner networks and tyres -> "does this car carry it?"
CARRIED = {
    "sprung_submass": lambda car: car.sprung_submass is not None,
    "damper_digressive": lambda car: any(c.digressive is not None for c in car.corners.values()),
}


def carried(pf: ParamsFile, effect: str) -> bool:
    """Is ``effect`` (a refine effect name) in the file's cars, hence simulated?  Network,
    tyre and unsprung-mass effects always are; the others only in files that store them
    (refined files written before the cars held them do not)."""
    test = CARRIED.get(effect)
    return test is None or any(test(car) for car in pf.cars.values())


def validate_session(
    pf: ParamsFile,
    sess: RigSession,
    *,
    band: tuple = DEFAULT_BAND,
    frf_band: tuple | None = None,
    points_per_decade: float | None = None,
    installation_spring: str | None = None,
    params_path=None,
) -> ValidationResult:
    """Compare the parameter set with every run of the session.

    Parameters
    ----------
    pf : ParamsFile
        From :func:`inerter.parameters.params_file.read_params`; one car per setup.
    sess : RigSession
        Merged rig data.
    band : (float, float)
        The chosen error band [Hz] (default 0.5-20 Hz, Table 5-22).
    frf_band : (float, float), optional
        FRF grid band [Hz] (default: the estimate's, clipped to each run's sweep).
    points_per_decade : float, optional
        FRF grid density (default: the estimate's).
    installation_spring : str, optional
        Top-level series spring the strut potentiometer does not span (default: the
        estimate's ``installation_spring``).

    Returns
    -------
    ValidationResult
    """
    summ = pf.summary or {}
    frf_band = frf_band or tuple(summ.get("bands", {}).get("frf", BANDS["frf"]))
    ppd = points_per_decade or float(summ.get("points_per_decade", 40.0))
    k_inst = installation_spring if installation_spring is not None else summ.get("installation_spring")
    if band[1] <= band[0]:
        raise InputError(f"band {band} is empty", field="--band", expected="F0,F1 with F0 < F1")
    st = sess.static
    mu = (
        np.asarray(st.unsprung_mass_kg, float)
        if st.unsprung_mass_kg is not None
        else np.array([pf.car.corners[c].unsprung_mass for c in CORNERS], float)
    )
    static_load = np.asarray(st.corner_weight_kg, float) * G
    cars = {}
    for rid, run in sess.runs.items():
        if run.setup not in pf.cars:
            raise InputError(
                f"run {rid!r} uses setup {run.setup!r}, which the parameter file has no car for",
                file=params_path,
                field="/setups",
                expected="one of " + ", ".join(sorted(pf.cars)),
            )
        if run.setup not in cars:
            cars[run.setup] = split_installation_spring(pf.cars[run.setup], k_inst)
    out = []
    with progress("validate", total=len(sess.runs)) as task:
        for rid, run in sess.runs.items():
            sim = simulate_run(cars[run.setup], run, sess.sample_rate_hz)
            lift = sim.pop("lift_off")
            srun = RigRun(
                mode=run.mode,
                amplitude_m=run.amplitude_m,
                f_start_hz=run.f_start_hz,
                f_end_hz=run.f_end_hz,
                duration_s=run.duration_s,
                setup=run.setup,
                signals=sim,
                sweep=run.sweep,
            )
            fm = run_frfs(
                rid, run, sess.sample_rate_hz, mu, st.installation_ratio, static_load, frf_band, ppd
            )
            fsim = run_frfs(
                rid, srun, sess.sample_rate_hz, mu, st.installation_ratio, static_load, frf_band, ppd
            )
            meas = {q: fm.channels[q] for q in list(SCORED) + ["pad_acc", "actuator_disp"]}
            simd = {q: fsim.channels[q] for q in SCORED}
            x_in = fm.input_amplitude()
            errs = score(meas, simd, fm.freq, x_in, static_load, band)
            out.append(
                RunComparison(rid, run.setup, run.mode, run.amplitude_m, fm.freq, meas, simd, errs, lift)
            )
            task.advance()
    return ValidationResult(report=build_report(out, band, pf), runs=out)


def build_report(runs: list, band: tuple, pf: ParamsFile | None = None) -> dict:
    """The JSON report: per-run errors, Table 5-21 style tables (full band and ``band``), overall."""
    metric = {
        q: {"acc": "eq. 5.11", "force": "eq. 5.12", "disp": "eq. 5.11 (displacement)"}[CHANNEL_METRIC[q]]
        for q in SCORED
    }
    per_run = {
        r.run_id: {
            "setup": r.setup,
            "mode": r.mode,
            "amplitude_m": r.amplitude,
            "f_range_hz": [float(r.freq[0]), float(r.freq[-1])],
            "model_lift_off": dict(zip(CORNERS, np.round(r.lift_off, 4).tolist(), strict=True)),
            "errors": {
                q: {w: dict(zip(CORNERS, r.errors[q][w].tolist(), strict=True)) for w in ("full", "band")}
                for q in SCORED
            },
        }
        for r in runs
    }
    effects = list((pf.summary or {}).get("effects_added", [])) if pf is not None else []
    unsim = [e for e in effects if not carried(pf, e)]
    return {
        "ok": True,
        "band_hz": list(band),
        "metrics": metric,
        "n_runs": len(runs),
        "runs": per_run,
        "table_full": table(runs, "full"),
        "table_band": table(runs, "band"),
        "overall_error_full": overall(runs, "full"),
        "overall_error_band": overall(runs, "band"),
        "effects_not_simulated": unsim,
    }
