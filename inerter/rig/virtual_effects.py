"""Named physical effects the virtual rig's truth model can switch on.

Each effect is a small class registered in :data:`EFFECTS`; it reads its own YAML
mapping and modifies a :class:`TruthSpec` (network expression, per-axle values, unsprung
mass rule, sprung submass, extra corner forces).  Effects are applied in the order of the
registry, whatever their order in the config, so network rewrites compose canonically:
``type1`` plus installation_stiffness, damper_top_mount, inerter_compliance and
inerter_friction is the thesis's type 2 (fig. 5-21).

Available (the shared effect names of docs/interfaces.md): installation_stiffness,
damper_top_mount, inerter_compliance, inerter_friction, tyre_nonlinear,
unsprung_mass_from_inertance, sprung_submass, damper_digressive.  Without tyre_nonlinear the
tyre is the car's ``tyre`` section (any registered tyre, linear included).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from inerter.config.node import ConfigNode
from inerter.errors import InputError

EFFECTS: dict[str, type] = {}


def register(name: str):
    """Class decorator adding an effect to :data:`EFFECTS`."""

    def deco(cls):
        cls.name = name
        EFFECTS[name] = cls
        return cls

    return deco


@dataclass
class TruthSpec:
    """What the effects act on (SI)."""

    expression: str
    values: dict  # axle ("front"/"rear") -> {name: value}
    installation_spring: str | None = None
    unsprung_growth: float = 0.0  # kg of unsprung mass per kg of inertance
    inertance_name: str = "b_s"
    submass: dict | None = None
    digressive: dict | None = None  # axle -> (c_low, v_knee, c_high)
    tyre: dict | None = None  # axle -> {param: value} of the exponential tyre (eq. 5.7-5.8)
    applied: list = field(default_factory=list)


def _axles(node: ConfigNode, name: str, unit: str, *, min=0.0) -> dict:
    sub = node.sub(name)
    out = {ax: sub.quantity(ax, unit, min=min) for ax in ("front", "rear")}
    sub.done()
    return out


def _substitute(expr: str, name: str, replacement: str, effect: str) -> str:
    pat = rf"\b{re.escape(name)}\b"
    if not re.search(pat, expr):
        raise InputError(
            f"effect {effect!r} needs element {name!r} in the network {expr!r}", field=f"effects.{effect}"
        )
    return re.sub(pat, replacement, expr)


class _Element:
    """An effect that rewrites the network around one element and adds one or two parameters."""

    target: str = ""
    template: str = ""
    params: tuple = ()

    def __init__(self, node: ConfigNode):
        self.vals = {p: _axles(node, p, unit, min=0.0) for p, unit in self.params}
        node.done()

    def apply(self, spec: TruthSpec) -> None:
        for p, _ in self.params:
            if re.search(rf"\b{p}\b", spec.expression):
                raise InputError(
                    f"the network already has {p!r}",
                    field=f"effects.{self.name}",
                    expected="a network without this effect's element",
                )
        spec.expression = _substitute(spec.expression, self.target, self.template, self.name)
        for p, _ in self.params:
            for ax in ("front", "rear"):
                spec.values[ax][p] = self.vals[p][ax]


@register("installation_stiffness")
class InstallationStiffness(_Element):
    """Compliance of the linkage in series with the whole unit (k_i, fig. 5-21)."""

    params = (("k_i", "N/m"),)

    def apply(self, spec):
        if "k_i" in spec.expression:
            raise InputError("the network already has 'k_i'", field="effects.installation_stiffness")
        spec.expression = f"series(k_i, {spec.expression})"
        for ax in ("front", "rear"):
            spec.values[ax]["k_i"] = self.vals["k_i"][ax]
        spec.installation_spring = "k_i"


@register("damper_top_mount")
class DamperTopMount(_Element):
    """Damper hysteresis as a spring k_m in series with the damper (fig. 5-12)."""

    target, template, params = "c_s", "series(c_s, k_m)", (("k_m", "N/m"),)


@register("inerter_compliance")
class InerterCompliance(_Element):
    """Inerter top-mount compliance k_m2 || c_m2 in series with the inerter (fig. 5-14)."""

    target, template = "b_s", "series(parallel(k_m2, c_m2), b_s)"
    params = (("k_m2", "N/m"), ("c_m2", "N*s/m"))


@register("inerter_friction")
class InerterFriction(_Element):
    """Viscous inerter friction c_m3 in parallel with the inerter (fig. 5-14)."""

    target, template, params = "b_s", "parallel(b_s, c_m3)", (("c_m3", "N*s/m"),)


@register("tyre_nonlinear")
class TyreNonlinear:
    """The exponential vertical tyre of eq. (5.7)-(5.8) instead of the car's tyre.

    Config: ``front``/``rear`` mappings of a, b, k_t0, d, n, c_t0 (defaults: Table 5-8).
    """

    DEFAULTS = {"front": "thesis-table-5-8-front", "rear": "thesis-table-5-8-rear"}

    def __init__(self, node: ConfigNode):
        from inerter.model.tyres.vertical import make_vertical_tyre, tyre_preset

        self.tyres = {}
        for ax in ("front", "rear"):
            if ax in node:
                sub = node.sub(ax)
                self.tyres[ax] = make_vertical_tyre("exponential", sub, file=node.file, field=sub.path)
                sub.done()
            else:
                self.tyres[ax] = tyre_preset(self.DEFAULTS[ax])
        node.done()

    def apply(self, spec):
        spec.tyre = dict(self.tyres)


@register("unsprung_mass_from_inertance")
class UnsprungMassGrowth:
    """Unsprung mass growing with the fitted inertance: m_u = m_u0 + kappa * b_s (section 5.5.3)."""

    def __init__(self, node: ConfigNode):
        self.kappa = node.quantity("kappa", "1", min=0.0, max=1.0)
        self.inertance = node.string("inertance", "b_s")
        node.done()

    def apply(self, spec):
        spec.unsprung_growth = self.kappa
        spec.inertance_name = self.inertance


@register("sprung_submass")
class SprungSubmass:
    """A secondary mass on a spring and damper inside the sprung mass (driver, engine; fig. 5-4)."""

    def __init__(self, node: ConfigNode):
        self.sub = {
            "mass": node.quantity("mass", "kg", min=0.0, strict_min=True),
            "stiffness": node.quantity("stiffness", "N/m", min=0.0, strict_min=True),
            "damping": node.quantity("damping", "N*s/m", min=0.0),
            "x": node.quantity("x", "m", 0.0),
            "y": node.quantity("y", "m", 0.0),
        }
        node.done()

    def apply(self, spec):
        spec.submass = dict(self.sub)


@register("damper_digressive")
class DigressiveDamper:
    """Bilinear damper: rate c_s up to the knee velocity, c_high above (section 5.5.3).

    Applied to the corner's wheel relative velocity as an extra force in parallel with the
    network, F = bilinear(v) - c_s v, so it is exact when the damper acts directly across
    the wheel terminals and an approximation behind a top mount or installation compliance.
    """

    def __init__(self, node: ConfigNode):
        self.knee = _axles(node, "knee_velocity", "m/s")
        self.high = _axles(node, "high_speed_rate", "N*s/m")
        node.done()

    def apply(self, spec):
        spec.digressive = {
            ax: (spec.values[ax].get("c_s", 0.0), self.knee[ax], self.high[ax]) for ax in ("front", "rear")
        }


def bilinear_excess(v: np.ndarray, c_low: np.ndarray, knee: np.ndarray, c_high: np.ndarray) -> np.ndarray:
    """Force of a bilinear damper minus its low-speed linear part [N].

    F(v) = c_low v for |v| <= knee, sign(v) (c_low knee + c_high (|v| - knee)) above.
    """
    av = np.abs(v)
    return np.where(av > knee, np.sign(v) * (c_high - c_low) * (av - knee), 0.0)


def load_effects(node: ConfigNode | None) -> list:
    """Effects named in the config's ``effects`` mapping, in registry order."""
    if node is None:
        return []
    for key in node.keys():
        if key not in EFFECTS:
            raise node.error(key, f"unknown effect {key!r}", expected="one of " + ", ".join(EFFECTS))
    out = [EFFECTS[name](node.sub(name)) for name in EFFECTS if name in node]
    node.done()
    return out
