"""The model refine fits: the declared car plus the effects added so far (plain data, SI).

Network values: ``shared[axle]`` holds every non-inertance element of the network (one
value per axle, all setups), ``inertance[setup][axle]`` the inertances of each setup with
inerters fitted (setups without inerters use the network with its inerter branch removed,
i.e. inertance 0).  ``extra`` holds the parameters of effects that are not network elements
(``kappa``, ``digressive``, ``submass``), ``tyre`` the tyre law per axle.

Free parameters are addressed by keys: ``("shared", axle, name)``, ``("inert", setup, axle,
name)``, ``("tyre", axle, name)``, ``("extra", group, name)``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from inerter.model.networks import parse_network, remove_inerters

AXLES = ("front", "rear")
_PARSED: dict = {}
_CONV: dict = {}


def _parse(expr: str):
    if expr not in _PARSED:
        _PARSED[expr] = parse_network(expr)
    return _PARSED[expr]


AXLE_OF = ("front", "front", "rear", "rear")


@dataclass
class RefineModel:
    """Declared model + effects (see the module docstring)."""

    sprung_mass: float
    pitch_inertia: float
    roll_inertia: float
    a: float
    b: float
    track_front: float
    track_rear: float
    installation_ratio: np.ndarray  # (4,)
    unsprung_mass: np.ndarray  # (4,) m_u0 [kg]
    static_load: np.ndarray  # (4,) [N]
    expression: str
    installation_spring: str | None
    shared: dict  # axle -> {name: value}
    inertance: dict  # setup -> axle -> {name: value}
    fitted: dict  # setup -> inerter fitted
    tyre: dict  # {"model": name, "front": {...}, "rear": {...}}
    extra: dict = field(default_factory=dict)
    effects: list = field(default_factory=list)

    def copy(self) -> RefineModel:
        return copy.deepcopy(self)

    @property
    def network(self):
        return _parse(self.expression)

    def inertance_names(self) -> list:
        net = self.network
        return [p for p in net.parameters if net.kinds[p] == "inerter"]

    def expression_for(self, setup: str) -> str:
        """The network of a setup: the full one with inerters fitted, else
        :func:`remove_inerters` of it (a series branch holding an inerter goes whole, with the
        type 2 mount and friction elements), as the estimate and the rig define a setup
        without inerters."""
        if self.fitted.get(setup) or not self.network.has_inerter:
            return self.expression
        if self.expression not in _CONV:
            _CONV[self.expression] = remove_inerters(self.network).expression
        return _CONV[self.expression]

    def values(self, setup: str, axle: str) -> dict:
        """Element values of one setup and axle: those of :meth:`expression_for`."""
        out = dict(self.shared[axle])
        for b in self.inertance_names():
            out[b] = (
                self.inertance.get(setup, {}).get(axle, {}).get(b, 0.0) if self.fitted.get(setup) else 0.0
            )
        names = _parse(self.expression_for(setup)).parameters
        return {k: v for k, v in out.items() if k in names}

    # -- free parameter access --------------------------------------------------
    def get(self, key: tuple) -> float:
        kind = key[0]
        if kind == "shared":
            return self.shared[key[1]][key[2]]
        if kind == "inert":
            return self.inertance[key[1]][key[2]][key[3]]
        if kind == "tyre":
            return self.tyre[key[1]][key[2]]
        return self.extra[key[1]][key[2]]

    def set(self, key: tuple, value: float) -> None:
        kind = key[0]
        if kind == "shared":
            self.shared[key[1]][key[2]] = value
        elif kind == "inert":
            self.inertance[key[1]][key[2]][key[3]] = value
        elif kind == "tyre":
            self.tyre[key[1]][key[2]] = value
        else:
            self.extra[key[1]][key[2]] = value

    def base_keys(self, setups=None) -> list:
        """Keys of the declared model's free parameters (network, inertances of ``setups``, tyre)."""
        keys = [("shared", ax, n) for ax in AXLES for n in self.shared[ax]]
        for s in setups if setups is not None else self.inertance:
            if s in self.inertance:
                keys += [("inert", s, ax, n) for ax in AXLES for n in self.inertance[s][ax]]
        keys += [("tyre", ax, n) for ax in AXLES for n in self.tyre[ax]]
        return keys

    def unsprung(self, setup: str) -> np.ndarray:
        """Unsprung mass per corner for a setup [kg] (m_u0 + kappa b_s with that effect)."""
        mu = np.asarray(self.unsprung_mass, float).copy()
        k = self.extra.get("unsprung", {}).get("kappa")
        if k:
            names = self.inertance_names()
            for i, ax in enumerate(AXLE_OF):
                vals = self.values(setup, ax)
                mu[i] += k * sum(vals.get(b, 0.0) for b in names)
        return mu


def key_name(key: tuple) -> str:
    """A readable name of a parameter key (``front/k_s``, ``setup1/rear/b_s``, ``tyre/front/a``)."""
    if key[0] == "shared":
        return f"{key[1]}/{key[2]}"
    if key[0] == "inert":
        return f"{key[1]}/{key[2]}/{key[3]}"
    return "/".join(key)
