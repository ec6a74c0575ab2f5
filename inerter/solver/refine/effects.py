"""Candidate effects: named model extensions with physical meaning, their own parameters and
the diagnostic signature they explain.  Names as in docs/interfaces.md ("Effect names").

Every effect is a small class registered in :data:`EFFECTS`; ``applicable`` says whether the
model and data allow it (a reason string if not), ``add`` returns the extended model with
start values, the keys of its own parameters and their bounds, ``evidence`` picks the
diagnosis numbers that speak for it.  Network effects rewrite the corner network expression
(fig. 5-21); the others act through the kernel (:mod:`.kernel`).
"""

from __future__ import annotations

import re

import numpy as np

from inerter.model.networks import parse_network
from inerter.model.tyres.vertical import ExponentialTyre
from inerter.solver.refine.model import AXLES, RefineModel

EFFECTS: dict[str, type] = {}


def register(name: str):
    """Class decorator adding an effect class to :data:`EFFECTS`."""

    def deco(cls):
        cls.name = name
        EFFECTS[name] = cls
        return cls

    return deco


class Effect:
    """Base: subclasses set ``meaning``, ``signature`` and implement ``add``."""

    name = ""
    meaning = ""
    signature = ""
    evidence_keys: tuple = ()

    def applicable(self, model: RefineModel, runs: list) -> str | None:
        return None

    def add(self, model: RefineModel, runs: list, diag: dict) -> tuple:
        raise NotImplementedError

    def evidence(self, diag: dict) -> dict:
        return {k: diag["summary"].get(k) for k in self.evidence_keys}


def _has(expr: str, name: str) -> bool:
    return re.search(rf"\b{re.escape(name)}\b", expr) is not None


def _sub(expr: str, name: str, template: str) -> str:
    return parse_network(re.sub(rf"\b{re.escape(name)}\b", template, expr, count=1)).expression


def _inertance(model: RefineModel) -> str | None:
    names = model.inertance_names()
    return names[0] if names else None


class _Network(Effect):
    """A rewrite of one element of the corner network adding one or two elements per axle."""

    target = ""
    template = ""
    params: tuple = ()
    evidence_keys = ("share_above_hub", "share_hub")

    def _target(self, model):
        return self.target

    def applicable(self, model, runs):
        t = self._target(model)
        if not t or not _has(model.expression, t):
            return f"the network has no element {t!r}"
        if any(_has(model.expression, p) for p in self.params):
            return "already in the network"
        return None

    def start(self, model, axle: str) -> dict:
        raise NotImplementedError

    def add(self, model, runs, diag):
        m = model.copy()
        m.expression = _sub(m.expression, self._target(m), self.template.format(t=self._target(m)))
        keys = []
        for ax in AXLES:
            st = self.start(m, ax)
            m.shared[ax].update(st)
            keys += [("shared", ax, p) for p in self.params]
        m.effects.append(self.name)
        return m, keys, {}


def _kmax(model, axle):
    return max([v for k, v in model.shared[axle].items() if k.startswith("k")] or [1e5])


def _kt(model, axle):
    t = model.tyre[axle]
    return t.get("k_t", t.get("k_t0", 2e5) + t.get("a", 0.0))


@register("installation_stiffness")
class InstallationStiffness(_Network):
    """Compliance of the linkage/mounting in series with the whole unit (k_i, fig. 5-21)."""

    meaning = "linkage and mounting compliance in series with the spring/damper unit"
    signature = "suspension dynamic stiffness flattens at high frequency; wheel vs strut travel differ"
    params = ("k_i",)

    def applicable(self, model, runs):
        if _has(model.expression, "k_i"):
            return "already in the network"
        return None

    def add(self, model, runs, diag):
        m = model.copy()
        m.expression = parse_network(f"series(k_i, {m.expression})").expression
        for ax in AXLES:
            m.shared[ax]["k_i"] = 5.0 * _kt(m, ax)
        m.installation_spring = "k_i"
        m.effects.append(self.name)
        return m, [("shared", ax, "k_i") for ax in AXLES], {}


@register("damper_top_mount")
class DamperTopMount(_Network):
    """Damper hysteresis / top mount as a spring k_m in series with the damper (fig. 5-12)."""

    meaning = "damper top-mount and oil compliance in series with the damper"
    signature = "damping falls off above the body mode; phase of the suspension force lags"
    target, template, params = "c_s", "series({t}, k_m)", ("k_m",)

    def start(self, model, axle):
        return {"k_m": 10.0 * _kmax(model, axle)}


@register("inerter_compliance")
class InerterCompliance(_Network):
    """Inerter top-mount compliance k_m2 || c_m2 in series with the inerter (fig. 5-14)."""

    meaning = "compliance and damping of the inerter mounting in series with the inerter"
    signature = "inerter setups only; apparent inertance falls above the hub mode"
    template, params = "series(parallel(k_m2, c_m2), {t})", ("k_m2", "c_m2")

    def _target(self, model):
        return _inertance(model)

    def start(self, model, axle):
        return {"k_m2": 10.0 * _kmax(model, axle), "c_m2": 0.3 * model.shared[axle].get("c_s", 1e3)}


@register("inerter_friction")
class InerterFriction(_Network):
    """Viscous inerter friction c_m3 in parallel with the inerter (fig. 5-14)."""

    meaning = "viscous friction of the ball screw and flywheel bearings"
    signature = "inerter setups only; extra damping growing with inertance"
    template, params = "parallel({t}, c_m3)", ("c_m3",)

    def _target(self, model):
        return _inertance(model)

    def start(self, model, axle):
        return {"c_m3": 0.1 * model.shared[axle].get("c_s", 1e3)}


@register("tyre_nonlinear")
class TyreNonlinear(Effect):
    """Exponential tyre, eq. (5.7)-(5.8): stiffness and damping fall with deflection and rate."""

    meaning = "tyre stiffness and damping decaying with deflection amplitude (eq. 5.7-5.8)"
    signature = "amplitude dependence around the hub mode in pad load and hub acceleration"
    evidence_keys = ("amplitude_dependence", "share_hub")

    def applicable(self, model, runs):
        return None if model.tyre["model"] == "linear" else f"the tyre is already {model.tyre['model']!r}"

    def add(self, model, runs, diag):
        m = model.copy()
        xs = np.concatenate([r.tyre_defl_amp.ravel() for r in runs])
        vs = np.concatenate([(r.omega * r.tyre_defl_amp).ravel() for r in runs])
        x_med, v_med = float(np.median(xs)), float(np.median(vs))
        new = {"model": "exponential"}
        start = (diag.get("context") or {}).get("tyre_start") or {}
        bounds = {}
        for ax in AXLES:
            k, c = m.tyre[ax]["k_t"], m.tyre[ax]["c_t"]
            new[ax] = {
                "a": 0.4 * k,
                "b": 0.5 / max(x_med, 1e-5),
                "k_t0": 0.75 * k,
                "d": 1.0 * c,
                "n": 0.5 / max(v_med, 1e-4),
                "c_t0": 0.6 * c,
            }
            # the estimate's describing-function fit of the measured tyre stiffness, if it is sane
            st = start.get(ax) or {}
            if st and all(np.isfinite(v) and v > 0 for v in st.values()) and 0.05 * k < st["k_t0"] < 2 * k:
                new[ax].update({p: float(st[p]) for p in new[ax]})
            # physical box: floors and decays within a decade of the linear fit
            bounds.update(
                {
                    ("tyre", ax, "k_t0"): (0.1 * k, 3.0 * k),
                    ("tyre", ax, "a"): (1e-3 * k, 5.0 * k),
                    ("tyre", ax, "b"): (1.0, ExponentialTyre.MAXIMA["b"]),
                    ("tyre", ax, "c_t0"): (1e-3 * c, 5.0 * c),
                    ("tyre", ax, "d"): (1e-3 * c, 100.0 * c),
                    ("tyre", ax, "n"): (0.05, ExponentialTyre.MAXIMA["n"]),
                }
            )
        m.tyre = new
        m.effects.append(self.name)
        keys = [("tyre", ax, p) for ax in AXLES for p in new[ax]]
        return m, keys, bounds


@register("unsprung_mass_from_inertance")
class UnsprungFromInertance(Effect):
    """Unsprung mass growing with the fitted flywheel: m_u = m_u0 + kappa b_s (section 5.5.3)."""

    meaning = "flywheel and inerter hardware adding unsprung mass in proportion to inertance"
    signature = "hub-mode residual growing with inertance across setups"
    evidence_keys = ("setup_dependence", "share_hub")

    def applicable(self, model, runs):
        if _inertance(model) is None:
            return "the network has no inerter"
        fitted = {r.setup for r in runs if model.fitted.get(r.setup)}
        if not fitted:
            return "no run with inerters fitted"
        return None

    def add(self, model, runs, diag):
        m = model.copy()
        m.extra["unsprung"] = {"kappa": 0.01}
        m.effects.append(self.name)
        return m, [("extra", "unsprung", "kappa")], {("extra", "unsprung", "kappa"): (1e-5, 2.0)}


@register("damper_digressive")
class DamperDigressive(Effect):
    """Bilinear damper: rate c_s up to the knee velocity, c_high above (section 5.5.3)."""

    meaning = "digressive damper: lower high-speed rate above a knee velocity"
    signature = "amplitude dependence of body and strut response above the body mode"
    evidence_keys = ("amplitude_dependence", "share_body", "share_hub")

    def applicable(self, model, runs):
        return None if _has(model.expression, "c_s") else "the network has no damper c_s"

    def add(self, model, runs, diag):
        m = model.copy()
        dig = {}
        bounds = {}
        for ax, sl in (("front", slice(0, 2)), ("rear", slice(2, 4))):
            v = np.concatenate([r.wheel_vel_amp[sl].ravel() for r in runs])
            dig[f"knee_{ax}"] = float(np.percentile(v, 60))
            dig[f"c_high_{ax}"] = 0.6 * m.shared[ax].get("c_s", 1e3)
            bounds[("extra", "digressive", f"knee_{ax}")] = (1e-4, 10.0)
            bounds[("extra", "digressive", f"c_high_{ax}")] = (1.0, 1e5)
        m.extra["digressive"] = dig
        m.effects.append(self.name)
        return m, [("extra", "digressive", k) for k in dig], bounds


@register("sprung_submass")
class SprungSubmass(Effect):
    """A secondary mass on a spring and damper inside the sprung mass (driver, engine; fig. 5-4)."""

    meaning = "a chassis/engine/driver mode: a secondary mass on a spring and damper in the sprung mass"
    signature = "narrow-band body-acceleration and apparent-mass residual, same in every setup and amplitude"
    evidence_keys = ("share_body_acc", "body_residual_peak_hz")

    def add(self, model, runs, diag):
        m = model.copy()
        fp = float(diag["summary"].get("body_residual_peak_hz") or 15.0)
        mass = 0.05 * m.sprung_mass
        k = mass * (2 * np.pi * fp) ** 2
        sub = {"mass": mass, "stiffness": k, "damping": 2 * 0.1 * np.sqrt(k * mass), "x": 0.0}
        m.extra["submass"] = sub
        m.effects.append(self.name)
        keys = [("extra", "submass", p) for p in ("mass", "stiffness", "damping")]
        if any(r.mode == "pitch" for r in runs):
            keys.append(("extra", "submass", "x"))
        bounds = {
            ("extra", "submass", "mass"): (1e-3 * m.sprung_mass, 0.6 * m.sprung_mass),
            ("extra", "submass", "x"): (-m.b, m.a),
        }
        return m, keys, bounds
