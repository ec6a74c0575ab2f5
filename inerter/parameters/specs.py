"""The parts of a ride parameter set (:mod:`inerter.parameters.car` describes the whole):
corner networks (:class:`NetworkSpec`), vertical tyres (:class:`TyreSpec`), digressive dampers,
sprung submasses, corners and axles.  SI units throughout; values are floats or equal-length
arrays (a batch of cars).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.networks import UNITS, Network, layout_expression, parse_network
from inerter.model.tyres import VERTICAL_TYRES, VerticalTyre, make_vertical_tyre

#: corner order used by every array of four
CORNERS = ("FL", "FR", "RL", "RR")
AXLES = ("front", "rear")
G = 9.80665  # standard gravity [m/s^2]


def _value(x, what: str):
    """A float or a 1-D float array (a batch), finite."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim > 1:
        raise InputError(f"got an array of shape {arr.shape}", field=what, expected="a number or a 1-D batch")
    if not np.all(np.isfinite(arr)):
        raise InputError("value is not finite", field=what, expected="finite numbers")
    return float(arr) if arr.ndim == 0 else arr


def _batch(values) -> int | None:
    n = None
    for v in values:
        if isinstance(v, np.ndarray):
            if n is not None and n != v.shape[0]:
                raise InputError(
                    f"batch sizes {n} and {v.shape[0]} differ",
                    field="batch",
                    expected="one batch size for all batched parameters",
                )
            n = v.shape[0]
    return n


@dataclass(frozen=True)
class NetworkSpec:
    """A suspension network: expression (see :func:`parse_network`) and element values (SI)."""

    expression: str
    values: Mapping[str, float | np.ndarray]

    @property
    def network(self) -> Network:
        return parse_network(self.expression)

    def scaled(self, factor) -> NetworkSpec:
        """The network with every element value times ``factor`` (admittance times ``factor``)."""
        return NetworkSpec(self.expression, {k: v * factor for k, v in self.values.items()})

    def to_tree(self) -> dict:
        return {"expression": self.expression, "values": dict(self.values)}

    @classmethod
    def from_tree(cls, tree: Mapping) -> NetworkSpec:
        vals = {k: _value(v, f"values.{k}") for k, v in tree["values"].items()}
        return cls(str(tree["expression"]), vals)

    @classmethod
    def from_config(cls, node: ConfigNode) -> NetworkSpec:
        """``{layout: type2, inerter: true}`` or ``{expression: ...}`` plus ``values``."""
        if "layout" in node and "expression" in node:
            raise node.error("expression", "give either layout or expression, not both")
        if "layout" in node:
            expr = layout_expression(
                node.string("layout"), node.boolean("inerter", True), file=node.file, field=node.key("layout")
            )
        else:
            expr = node.string("expression")
        net = parse_network(expr, file=node.file, field=node.key("expression"))
        vnode = node.sub("values")
        vals = {name: vnode.quantity(name, UNITS[kind], min=0) for name, kind in net.kinds.items()}
        vnode.done()
        node.done()
        return cls(net.expression, vals)


def split_series_spring(spec: NetworkSpec, name: str | None) -> tuple:
    """Take the spring ``name`` out of the top-level series combination of ``spec``.

    ``series(k_i, rest)`` -> ``(NetworkSpec(rest), k_i value)``: the installation spring as
    :attr:`Corner.installation_stiffness` (the ride model's strut displacement then does
    not span it, like a rig's damper potentiometer).  Returns ``(spec, None)`` unchanged
    when ``name`` is None or not a spring directly in a top-level series.
    """
    from inerter.model.networks.tree import Combo, Element

    if not name:
        return spec, None
    tree = parse_network(spec.expression).tree
    if not (isinstance(tree, Combo) and tree.op == "series"):
        return spec, None
    hit = [ch for ch in tree.children if isinstance(ch, Element) and ch.name == name and ch.kind == "spring"]
    if not hit or name not in spec.values:
        return spec, None
    rest = [ch for ch in tree.children if ch is not hit[0]]
    expr = rest[0].expression() if len(rest) == 1 else Combo("series", tuple(rest)).expression()
    vals = {k: v for k, v in spec.values.items() if k != name}
    return NetworkSpec(parse_network(expr).expression, vals), spec.values[name]


@dataclass(frozen=True)
class TyreSpec:
    """A vertical tyre: registry name (``VERTICAL_TYRES``) and parameters (SI floats)."""

    model: str
    params: Mapping[str, float]

    def make(self) -> VerticalTyre:
        return make_vertical_tyre(self.model, dict(self.params))

    def to_tree(self) -> dict:
        return {"model": self.model, "params": {k: float(v) for k, v in self.params.items()}}

    @classmethod
    def from_tree(cls, tree: Mapping) -> TyreSpec:
        return cls(str(tree["model"]), {k: float(v) for k, v in tree["params"].items()})

    @classmethod
    def from_config(cls, node: ConfigNode) -> TyreSpec:
        model = node.string("model", choices=list(VERTICAL_TYRES))
        tyre = make_vertical_tyre(model, node.sub("params"), file=node.file, field=node.key("model"))
        pnode = node.sub("params")
        for k in tyre.as_dict():  # mark read, then reject unknown keys
            pnode.raw(k)
        pnode.done()
        node.done()
        return cls(model, tyre.as_dict())


def _fields_tree(obj, names) -> dict:
    return {k: getattr(obj, k) for k in names}


def _fields_from_tree(cls, t: Mapping, names, what: str):
    unknown = set(t) - set(names)
    if unknown:
        raise InputError(f"unknown keys {sorted(unknown)}", field=what, expected=", ".join(names))
    return cls(**{k: _value(t[k], f"{what}.{k}") for k in names})


@dataclass(frozen=True)
class DigressiveDamper:
    """Bilinear damper law of a corner (module docstring): c_low, c_high [N s/m], v_knee [m/s]."""

    c_low: float | np.ndarray
    v_knee: float | np.ndarray
    c_high: float | np.ndarray

    FIELDS = ("c_low", "v_knee", "c_high")

    def to_tree(self) -> dict:
        return _fields_tree(self, self.FIELDS)

    @classmethod
    def from_tree(cls, t: Mapping) -> DigressiveDamper:
        return _fields_from_tree(cls, t, cls.FIELDS, "digressive")

    @classmethod
    def from_config(cls, node: ConfigNode) -> DigressiveDamper:
        out = cls(
            c_low=node.quantity("c_low", "N*s/m", min=0),
            v_knee=node.quantity("v_knee", "m/s", min=0, strict_min=True),
            c_high=node.quantity("c_high", "N*s/m", min=0),
        )
        node.done()
        return out


@dataclass(frozen=True)
class SprungSubmass:
    """Secondary mass inside the sprung mass (fig. 5-4): mass [kg], stiffness [N/m],
    damping [N s/m] to the body, position x ahead of and y left of the sprung CoG [m]."""

    mass: float | np.ndarray
    stiffness: float | np.ndarray
    damping: float | np.ndarray
    x: float | np.ndarray = 0.0
    y: float | np.ndarray = 0.0

    FIELDS = ("mass", "stiffness", "damping", "x", "y")

    def to_tree(self) -> dict:
        return _fields_tree(self, self.FIELDS)

    @classmethod
    def from_tree(cls, t: Mapping) -> SprungSubmass:
        return _fields_from_tree(cls, t, cls.FIELDS, "sprung_submass")

    @classmethod
    def from_config(cls, node: ConfigNode) -> SprungSubmass:
        out = cls(
            mass=node.quantity("mass", "kg", min=0, strict_min=True),
            stiffness=node.quantity("stiffness", "N/m", min=0, strict_min=True),
            damping=node.quantity("damping", "N*s/m", min=0),
            x=node.quantity("x", "m", 0.0),
            y=node.quantity("y", "m", 0.0),
        )
        node.done()
        return out


@dataclass(frozen=True)
class Corner:
    """One corner: unsprung mass [kg], IR [-], network, installation stiffness [N/m], tyre,
    static load [N], digressive damper law."""

    unsprung_mass: float | np.ndarray
    installation_ratio: float | np.ndarray
    network: NetworkSpec
    tyre: TyreSpec
    installation_stiffness: float | np.ndarray | None = None
    static_load: float | np.ndarray | None = None
    digressive: DigressiveDamper | None = None

    def to_tree(self) -> dict:
        out = {
            "unsprung_mass": self.unsprung_mass,
            "installation_ratio": self.installation_ratio,
            "installation_stiffness": self.installation_stiffness,
            "static_load": self.static_load,
            "network": self.network.to_tree(),
            "tyre": self.tyre.to_tree(),
        }
        if self.digressive is not None:
            out["digressive"] = self.digressive.to_tree()
        return out

    @classmethod
    def from_tree(cls, t: Mapping) -> Corner:
        opt = lambda k: None if t.get(k) is None else _value(t[k], k)  # noqa: E731
        dig = t.get("digressive")
        return cls(
            _value(t["unsprung_mass"], "unsprung_mass"),
            _value(t["installation_ratio"], "installation_ratio"),
            NetworkSpec.from_tree(t["network"]),
            TyreSpec.from_tree(t["tyre"]),
            opt("installation_stiffness"),
            opt("static_load"),
            None if dig is None or isinstance(dig, str) else DigressiveDamper.from_tree(dig),
        )


@dataclass(frozen=True)
class Axle:
    """Per-axle elements: heave (third) element, its IR, anti-roll stiffness [N/m]."""

    heave: NetworkSpec | None = None
    heave_installation_ratio: float | np.ndarray = 1.0
    anti_roll_stiffness: float | np.ndarray = 0.0

    def to_tree(self) -> dict:
        out = {
            "heave_installation_ratio": self.heave_installation_ratio,
            "anti_roll_stiffness": self.anti_roll_stiffness,
        }
        if self.heave is not None:
            out["heave"] = self.heave.to_tree()
        return out

    @classmethod
    def from_tree(cls, t: Mapping) -> Axle:
        heave = NetworkSpec.from_tree(t["heave"]) if "heave" in t else None
        return cls(
            heave,
            _value(t["heave_installation_ratio"], "heave_installation_ratio"),
            _value(t["anti_roll_stiffness"], "anti_roll_stiffness"),
        )
