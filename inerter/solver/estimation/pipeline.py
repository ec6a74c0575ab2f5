"""``inerter estimate``: rig sessions -> estimated car parameter sets (one per setup).

Order (chapter 4.5, 5.5): static data (eq. 4.1-4.7) -> lift-off screening -> per-run FRFs
and derived FRFs -> staged network fit per axle -> tyre fit -> body inertias -> car
parameter sets (:class:`inerter.parameters.car.CarParameters`).  The fits use the whole
declared network; in the cars a top-level series ``installation_spring`` (default k_i) is
``Corner.installation_stiffness`` and the rest is the corner network (the report's
``setups[..].network``/``values`` keep the declared network).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from inerter.errors import AnalysisError, InputError
from inerter.parameters.car import CarParameters, Corner, NetworkSpec, TyreSpec, split_series_spring
from inerter.progress import progress
from inerter.rig.format import CORNERS, RigSession, read_rig
from inerter.solver.estimation.body_tyre import fit_inertias, fit_tyres
from inerter.solver.estimation.liftoff import detect_liftoff
from inerter.solver.estimation.run_frfs import run_frfs
from inerter.solver.estimation.stages import staged_fit
from inerter.solver.estimation.static import G, sprung_summary, weight_summary

AXLE_OF = {"FL": "front", "FR": "front", "RL": "rear", "RR": "rear"}


@dataclass
class EstimateResult:
    """Everything ``estimate`` produces (the report is JSON-serialisable)."""

    report: dict
    cars: dict  # setup -> CarParameters (None where not estimable)
    frfs: list = field(default_factory=list)
    fits: list = field(default_factory=list)
    tyre_data: dict = field(default_factory=dict)


def merge_sessions(paths: list) -> tuple[RigSession, dict]:
    """Read rig files and merge their setups and runs (ids prefixed by the file stem on a clash).

    The static data of the first file are used; the others must agree in geometry.
    """
    if not paths:
        raise InputError("no rig file given", field="RIG.h5", expected="at least one inerter-rig/1 file")
    sessions = [(Path(p), read_rig(p)) for p in paths]
    p0, base = sessions[0]
    setups, runs, origin = dict(base.setups), dict(base.runs), {k: str(p0) for k in base.runs}
    for p, s in sessions[1:]:
        if abs(s.sample_rate_hz - base.sample_rate_hz) > 1e-9 * base.sample_rate_hz:
            raise InputError(
                f"sample rate {s.sample_rate_hz:g} Hz differs from {p0} ({base.sample_rate_hz:g} Hz)",
                file=p,
                field="/@sample_rate_hz",
                expected="one sample rate for all sessions",
            )
        if abs(s.static.wheelbase_m - base.static.wheelbase_m) > 1e-6:
            raise InputError(
                "wheelbase differs from the first file",
                file=p,
                field="/static/@wheelbase_m",
                expected=f"{base.static.wheelbase_m:g} m",
            )
        for sid, st in s.setups.items():
            if sid in setups and setups[sid].inerter_fitted != st.inerter_fitted:
                raise InputError(f"setup {sid!r} differs from {p0}", file=p, field=f"/setups/{sid}")
            setups.setdefault(sid, st)
        for rid, r in s.runs.items():
            key = rid if rid not in runs else f"{p.stem}:{rid}"
            runs[key], origin[key] = r, str(p)
    merged = RigSession(base.sample_rate_hz, base.vehicle, base.static, setups, runs, base.created)
    return merged, origin


def estimate(paths: list, settings) -> EstimateResult:
    """Estimate car parameter sets from rig sessions (module docstring).

    Parameters
    ----------
    paths : list of path
        inerter-rig/1 files.
    settings : EstimateSettings

    Returns
    -------
    EstimateResult
    """
    sess, origin = merge_sessions(paths)
    st = sess.static
    wb = st.wheelbase_m
    weights = weight_summary(st.corner_weight_kg, wb)  # eq. (4.1)-(4.6)
    if settings.unsprung_mass is not None:
        mu = np.array([settings.unsprung_mass[AXLE_OF[c]] for c in CORNERS])
    elif st.unsprung_mass_kg is not None:
        mu = np.asarray(st.unsprung_mass_kg, float)
    else:
        raise InputError(
            "no measured unsprung masses",
            file=paths[0],
            field="/static/unsprung_mass_kg",
            expected="the eq. (4.7) measurement in the rig file or unsprung_mass in the config",
        )
    sprung = sprung_summary(st.corner_weight_kg, mu, wb)
    static_load = np.asarray(st.corner_weight_kg, float) * G
    lift, usable = {}, []
    with progress("estimate: FRFs", total=len(sess.runs)) as task:
        for rid, run in sess.runs.items():
            t = np.arange(run.n_samples) / sess.sample_rate_hz
            lo = detect_liftoff(
                run.signals["pad_load"],
                static_load,
                t,
                run.f_start_hz,
                run.f_end_hz,
                run.duration_s,
                settings.liftoff_fraction,
            )
            lift[rid] = lo
            if not lo["lifted"]:
                usable.append(
                    run_frfs(
                        rid,
                        run,
                        sess.sample_rate_hz,
                        mu,
                        st.installation_ratio,
                        static_load,
                        settings.bands["frf"],
                        settings.points_per_decade,
                    )
                )
            task.advance()
    if not usable:
        raise AnalysisError("every run lifted a tyre off the pad; no linear model can be fitted")
    setups = {sid: s.inerter_fitted for sid, s in sess.setups.items()}
    with progress("estimate: network fits", total=2 * len(setups)) as task:
        stages = staged_fit(usable, setups, settings, task=task)
    tyres, tyre_data, tyre_params = fit_tyres(usable, settings)
    a, b = sprung["a_sprung"], sprung["b_sprung"]
    inert, inert_params = fit_inertias(usable, st, a, b, settings)
    cars = {}
    for sid in setups:
        vals = stages["values"][sid]
        if (
            any(vals[ax] is None for ax in ("front", "rear"))
            or "pitch_inertia" not in inert
            or "roll_inertia" not in inert
        ):
            cars[sid] = None
            continue
        corners = {}
        for i, c in enumerate(CORNERS):
            # the series installation spring is the corner's installation stiffness (the
            # ride model's strut displacement then does not span it, like the potentiometer)
            spec, k_inst = split_series_spring(
                NetworkSpec(stages["networks"][sid], dict(vals[AXLE_OF[c]])), settings.installation_spring
            )
            corners[c] = Corner(
                unsprung_mass=float(mu[i]),
                installation_ratio=float(st.installation_ratio[i]),
                network=spec,
                tyre=TyreSpec(tyres[AXLE_OF[c]]["model"], tyres[AXLE_OF[c]]["params"]),
                installation_stiffness=None if k_inst is None else float(k_inst),
                static_load=float(static_load[i]),
            )
        cars[sid] = CarParameters(
            sprung_mass=float(sprung["sprung_mass"]),
            pitch_inertia=float(inert["pitch_inertia"]),
            roll_inertia=float(inert["roll_inertia"]),
            a=float(a),
            b=float(b),
            track_front=st.track_front_m,
            track_rear=st.track_rear_m,
            corners=corners,
            name=f"{sess.vehicle} / {sid}",
            source="inerter estimate: " + ", ".join(map(str, paths)),
        )
    static_params = [
        {
            "name": n,
            "axle": "body",
            "setup": "all",
            "stage": "static",
            "value": float(v),
            "unit": u,
            "stderr": None,
            "rel_stderr": None,
            "flags": [],
            "source_runs": [],
        }
        for n, v, u in (
            ("total_mass", weights["total_mass"], "kg"),
            ("long_wdist", weights["long_wdist"], "%"),
            ("lat_wdist", weights["lat_wdist"], "%"),
            ("diag_wdist", weights["diag_wdist"], "%"),
            ("a", a, "m"),
            ("b", b, "m"),
            ("sprung_mass", sprung["sprung_mass"], "kg"),
        )
    ]
    static_params += [
        {
            "name": "m_u",
            "axle": c,
            "setup": "all",
            "stage": "static",
            "value": float(mu[i]),
            "unit": "kg",
            "stderr": None,
            "rel_stderr": None,
            "flags": [],
            "source_runs": [],
        }
        for i, c in enumerate(CORNERS)
    ]
    lifted = {k: v for k, v in lift.items() if v["lifted"]}
    report = {
        "ok": True,
        "network": settings.network,
        "tyre_model": settings.tyre,
        "installation_spring": settings.installation_spring,
        "rig_files": [str(p) for p in paths],
        "n_runs": len(sess.runs),
        "n_used": len(usable),
        "lifted_off": lifted,
        "static": {
            "total_mass": weights["total_mass"],
            "long_wdist": weights["long_wdist"],
            "lat_wdist": weights["lat_wdist"],
            "diag_wdist": weights["diag_wdist"],
            "a_total": weights["a"],
            "b_total": weights["b"],
            "sprung_mass": sprung["sprung_mass"],
            "a": a,
            "b": b,
            "unsprung_mass": mu.tolist(),
        },
        "setups": {
            sid: {
                "inerter_fitted": f,
                "network": stages["networks"][sid],
                "values": stages["values"][sid],
                "car": cars[sid] is not None,
            }
            for sid, f in setups.items()
        },
        "parameters": static_params + stages["parameters"] + tyre_params + inert_params,
        "fits": [{k: v for k, v in f.items() if k != "residual"} for f in stages["fits"]],
        "flagged": sorted(
            {
                f"{p['axle']}/{p['setup']}/{p['name']}"
                for p in stages["parameters"] + tyre_params + inert_params
                if p["flags"]
            }
        ),
    }
    return EstimateResult(report=report, cars=cars, frfs=usable, fits=stages["fits"], tyre_data=tyre_data)
