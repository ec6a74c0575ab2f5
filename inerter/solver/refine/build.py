"""From the estimate (declared model) to a :class:`~.model.RefineModel` and back to car
parameter sets (one :class:`~inerter.parameters.car.CarParameters` per setup)."""

from __future__ import annotations

import dataclasses

import numpy as np

from inerter.errors import AnalysisError
from inerter.model.networks import parse_network, remove_inerters
from inerter.parameters.car import (
    CORNERS,
    CarParameters,
    Corner,
    DigressiveDamper,
    NetworkSpec,
    SprungSubmass,
    TyreSpec,
    split_series_spring,
)
from inerter.solver.estimation.static import G
from inerter.solver.refine.model import AXLE_OF, AXLES, RefineModel


def from_estimate(res, session, settings) -> RefineModel:
    """The declared model as fitted by ``estimate`` (an EstimateResult)."""
    rep = res.report
    car = next((c for c in res.cars.values() if c is not None), None)
    if car is None:
        raise AnalysisError(
            "the declared model could not be estimated for any setup (pitch/roll runs missing?)"
        )
    st = session.static
    fitted = {sid: bool(v["inerter_fitted"]) for sid, v in rep["setups"].items()}
    full = parse_network(settings.network)
    have_fitted = [sid for sid, f in fitted.items() if f and rep["setups"][sid]["values"].get("front")]
    net = full if have_fitted else remove_inerters(full)
    inert_names = [p for p in net.parameters if net.kinds[p] == "inerter"]
    src = (
        have_fitted[0]
        if have_fitted
        else next(sid for sid in fitted if rep["setups"][sid]["values"].get("front"))
    )
    shared = {
        ax: {k: float(v) for k, v in rep["setups"][src]["values"][ax].items() if k not in inert_names}
        for ax in AXLES
    }
    inertance = {
        sid: {ax: {b: float(rep["setups"][sid]["values"][ax][b]) for b in inert_names} for ax in AXLES}
        for sid in have_fitted
    }
    tyre = {
        "model": car.corners["FL"].tyre.model,
        "front": dict(car.corners["FL"].tyre.params),
        "rear": dict(car.corners["RL"].tyre.params),
    }
    mu = np.array([car.corners[c].unsprung_mass for c in CORNERS], float)
    return RefineModel(
        sprung_mass=float(car.sprung_mass),
        pitch_inertia=float(car.pitch_inertia),
        roll_inertia=float(car.roll_inertia),
        a=float(car.a),
        b=float(car.b),
        track_front=float(car.track_front),
        track_rear=float(car.track_rear),
        installation_ratio=np.asarray(st.installation_ratio, float),
        unsprung_mass=mu,
        static_load=np.asarray(st.corner_weight_kg, float) * G,
        expression=net.expression,
        installation_spring=settings.installation_spring,
        shared=shared,
        inertance=inertance,
        fitted={sid: fitted[sid] and sid in inertance for sid in fitted},
        tyre=tyre,
    )


def _submass(m: RefineModel) -> tuple:
    """The kernel's submass as a car's: (SprungSubmass or None, d [m], pitch inertia [kg m^2]).

    The kernel (:mod:`.kernel`) puts a body of mass M - m and pitch inertia I_p at its
    reference point R and the submass m at x ahead of R.  A car declares the locked whole
    about its CoG C, which lies d = m x / M ahead of R; so the car's CoG distances are
    a - d, b + d, the submass sits at x - d, and the locked whole has the pitch inertia
    I_p + m x^2 (M - m) / M about C (parallel axes).  The car's body (declared minus the
    locked point mass) is then exactly the kernel's body.  The kernel's submass lies on the
    roll axis (y = 0).
    """
    sub = m.extra.get("submass")
    if not sub:
        return None, 0.0, m.pitch_inertia
    mass, x, M = float(sub["mass"]), float(sub.get("x", 0.0)), m.sprung_mass
    d = mass * x / M
    out = SprungSubmass(
        mass=mass, stiffness=float(sub["stiffness"]), damping=float(sub["damping"]), x=x - d, y=0.0
    )
    return out, d, m.pitch_inertia + mass * x**2 * (M - mass) / M


def _digressive(m: RefineModel, axle: str, vals: dict) -> DigressiveDamper | None:
    """The kernel's bilinear damper of an axle (wheel frame, low-speed rate = the network's c_s)."""
    dig = m.extra.get("digressive")
    if not dig:
        return None
    return DigressiveDamper(
        c_low=float(vals.get("c_s", 0.0)),
        v_knee=float(dig[f"knee_{axle}"]),
        c_high=float(dig[f"c_high_{axle}"]),
    )


def to_cars(m: RefineModel, template: CarParameters, setups) -> dict:
    """Car parameter sets per setup of the refined model: network effects, tyre, unsprung
    mass, sprung submass and digressive dampers; a top-level series installation spring
    (``m.installation_spring``) is written as ``Corner.installation_stiffness``.  Values are
    wheel-frame (``network_frame="wheel"``), as refine fits them.
    """
    full = parse_network(m.expression)
    conv = remove_inerters(full) if full.has_inerter else full
    sub, d, pitch = _submass(m)
    cars = {}
    for sid in setups:
        net = full if m.fitted.get(sid) else conv
        mu = m.unsprung(sid)
        corners = {}
        for i, cn in enumerate(CORNERS):
            ax = AXLE_OF[i]
            vals = m.values(sid, ax)
            c0 = template.corners[cn]
            spec = NetworkSpec(net.expression, {p: float(vals[p]) for p in net.parameters})
            spec, k_inst = split_series_spring(spec, m.installation_spring)
            corners[cn] = Corner(
                unsprung_mass=float(mu[i]),
                installation_ratio=float(m.installation_ratio[i]),
                network=spec,
                tyre=TyreSpec(m.tyre["model"], dict(m.tyre[ax])),
                installation_stiffness=None if k_inst is None else float(k_inst),
                static_load=c0.static_load,
                digressive=_digressive(m, ax, vals),
            )
        cars[sid] = dataclasses.replace(
            template,
            corners=corners,
            network_frame="wheel",
            a=m.a - d,
            b=m.b + d,
            pitch_inertia=pitch,
            sprung_submass=sub,
            name=f"{template.name.split(' / ')[0]} / {sid} (refined)",
            source=template.source.replace("estimate", "refine"),
        )
    return cars
