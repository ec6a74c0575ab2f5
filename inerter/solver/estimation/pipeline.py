"""``inerter estimate``: rig sessions -> estimated car parameter sets (one per setup).

Order (chapter 4.5, 5.5): static data (eq. 4.1-4.7) -> lift-off screening -> per-run FRFs
and derived FRFs -> staged network fit per axle -> tyre fit -> body inertias -> car
parameter sets (:class:`inerter.parameters.car.CarParameters`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from inerter.errors import AnalysisError, InputError
from inerter.parameters.car import CarParameters, Corner, NetworkSpec, TyreSpec
from inerter.progress import progress
from inerter.rig.format import CORNERS, RigSession, read_rig
from inerter.solver.estimation.inertia import apparent_inertia, band_estimate
from inerter.solver.estimation.liftoff import detect_liftoff
from inerter.solver.estimation.run_frfs import run_frfs
from inerter.solver.estimation.stages import staged_fit
from inerter.solver.estimation.static import G, sprung_summary, weight_summary
from inerter.solver.estimation.tyre_fit import fit_exponential_tyre, fit_linear_tyre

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


def _tyre_points(frfs, corners, band_k, band_c):
    """Stiffness vs deflection amplitude and damping vs rate amplitude (eq. 4.18-4.19)."""
    xk, yk, wk, nk, xc, yc, wc, nc = ([] for _ in range(8))
    for fr in frfs:
        amp = fr.input_amplitude()
        sk = (fr.freq >= band_k[0]) & (fr.freq <= band_k[1])
        sc = (fr.freq >= band_c[0]) & (fr.freq <= band_c[1])
        for i in corners:
            X = np.abs(fr.derived["x_tyre"][i]) * amp
            xk.append(X[sk]), yk.append(fr.derived["k_t"][i][sk]), wk.append(fr.weights["k_tyre"][i][sk])
            nk.append(fr.n_independent[sk])
            (
                xc.append((X * fr.omega)[sc]),
                yc.append(fr.derived["c_t"][i][sc]),
                wc.append(fr.weights["k_tyre"][i][sc]),
            )
            nc.append(fr.n_independent[sc])
    cat = lambda v: np.concatenate(v) if v else np.zeros(0)  # noqa: E731
    return tuple(cat(v) for v in (xk, yk, wk, nk, xc, yc, wc, nc))


def _tyres(frfs, settings) -> tuple[dict, dict, list]:
    out, data, params = {}, {}, []
    for axle, corners in (("front", (0, 1)), ("rear", (2, 3))):
        xk, yk, wk, nk, xc, yc, wc, nc = _tyre_points(
            frfs, corners, settings.bands["tyre_stiffness"], settings.bands["tyre_damping"]
        )
        data[axle] = {
            "deflection_amplitude": xk,
            "k_t": yk,
            "weight_k": wk,
            "rate_amplitude": xc,
            "c_t": yc,
            "weight_c": wc,
        }
        if settings.tyre == "linear":
            r = fit_linear_tyre(None, yk, wk, None, yc, wc, n_ind_k=nk.sum(), n_ind_c=nc.sum())
            r["flags"] = {k: [] for k in r["values"]}
        else:
            r = fit_exponential_tyre(
                xk, yk, wk, xc, yc, wc, n_ind_k=nk.sum(), n_ind_c=nc.sum(), seed=settings.seed
            )
        units = {
            "k_t": "N/m",
            "c_t": "N*s/m",
            "a": "N/m",
            "b": "1/m",
            "k_t0": "N/m",
            "d": "N*s/m",
            "n": "s/m",
            "c_t0": "N*s/m",
        }
        for n, v in r["values"].items():
            se = r["stderr"][n]
            params.append(
                {
                    "name": n,
                    "axle": axle,
                    "setup": "all",
                    "stage": "tyre",
                    "value": v,
                    "unit": units[n],
                    "stderr": se if np.isfinite(se) else None,
                    "rel_stderr": se / v if np.isfinite(se) and v > 0 else None,
                    "flags": r["flags"][n],
                    "source_runs": [f.run_id for f in frfs],
                }
            )
        out[axle] = {"model": settings.tyre, "params": dict(r["values"])}
    return out, data, params


def _inertias(frfs, static, a, b, band) -> tuple[dict, list]:
    res, params = {}, []
    for mode, name, unit in (
        ("heave", "sprung_mass_dynamic", "kg"),
        ("pitch", "pitch_inertia", "kg*m^2"),
        ("roll", "roll_inertia", "kg*m^2"),
    ):
        vals, ws, ids = [], [], []
        for fr in frfs:
            if fr.mode != mode:
                continue
            sel = (fr.freq >= band[0]) & (fr.freq <= band[1])
            J = apparent_inertia(
                fr.derived["susp_force"][:, sel],
                fr.channels["body_acc"][:, sel],
                mode,
                a=a,
                b=b,
                track_front=static.track_front_m,
                track_rear=static.track_rear_m,
            )
            vals.append(J), ws.append(fr.coherence["body_acc"][:, sel].min(axis=0)), ids.append(fr.run_id)
        if not vals:
            continue
        v, w = np.concatenate(vals), np.concatenate(ws)
        mu, se = band_estimate(v, w)
        res[name] = mu
        params.append(
            {
                "name": name,
                "axle": "body",
                "setup": "all",
                "stage": "inertia",
                "value": mu,
                "unit": unit,
                "stderr": se if np.isfinite(se) else None,
                "rel_stderr": se / mu if mu else None,
                "flags": [] if se < 0.05 * abs(mu) else ["poorly_determined"],
                "source_runs": ids,
            }
        )
    return res, params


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
    tyres, tyre_data, tyre_params = _tyres(usable, settings)
    a, b = sprung["a_sprung"], sprung["b_sprung"]
    inert, inert_params = _inertias(usable, st, a, b, settings.bands["inertia"])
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
        corners = {
            c: Corner(
                unsprung_mass=float(mu[i]),
                installation_ratio=float(st.installation_ratio[i]),
                network=NetworkSpec(stages["networks"][sid], dict(vals[AXLE_OF[c]])),
                tyre=TyreSpec(tyres[AXLE_OF[c]]["model"], tyres[AXLE_OF[c]]["params"]),
                static_load=float(static_load[i]),
            )
            for i, c in enumerate(CORNERS)
        }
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
