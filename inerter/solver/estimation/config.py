"""Settings of ``inerter estimate`` (configs/estimate/*.yaml), with the defaults that make
``inerter estimate RIG.h5`` work with no config at all (layout type2, linear tyre).

Keys: ``network`` (layout name or expression), ``tyre`` (linear | exponential),
``installation_spring`` (name of a spring in series at the top of the network, measured by
the strut potentiometer not spanning it; default k_i when present), ``bands`` (frf,
suspension, tyre_stiffness, tyre_damping, inertia: [lo, hi]), ``fit`` (n_starts, seed,
rel_se_flag), ``liftoff_fraction``, ``bounds`` (name: [initial, lower, upper]),
``unsprung_mass`` (front, rear; overrides the rig file), ``points_per_decade``, ``pitch_inertia``
and ``roll_inertia`` (known values, used only when the session has no pitch or roll run).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from inerter.config.node import ConfigNode
from inerter.model.networks import LAYOUTS, UNITS, parse_network
from inerter.solver.estimation.liftoff import LIFTOFF_FRACTION
from inerter.solver.estimation.network_fit import REL_SE_FLAG

TYRE_FITS = ("linear", "exponential")
#: default [initial, lower, upper] per element kind (SI); multi-start covers the box
KIND_BOUNDS = {"spring": (1e5, 1e3, 1e8), "damper": (1e3, 10.0, 1e5), "inerter": (10.0, 0.05, 2000.0)}
BANDS = {
    "frf": (0.75, 34.0),
    "suspension": (1.0, 30.0),
    "tyre_stiffness": (3.0, 12.0),
    "tyre_damping": (15.0, 28.0),
    "inertia": (1.0, 6.0),
}


@dataclass
class EstimateSettings:
    """Everything the estimation pipeline needs besides the rig data (SI, bands in Hz)."""

    network: str = LAYOUTS["type2"]
    tyre: str = "linear"
    installation_spring: str | None = None
    bands: dict = field(default_factory=lambda: dict(BANDS))
    n_starts: int = 12
    seed: int = 0
    rel_se_flag: float = REL_SE_FLAG
    liftoff_fraction: float = LIFTOFF_FRACTION
    bounds: dict = field(default_factory=dict)
    unsprung_mass: dict | None = None
    points_per_decade: float = 40.0
    known: dict = field(default_factory=dict)  # pitch_inertia, roll_inertia used when not measured

    def finish(self) -> EstimateSettings:
        """Resolve the installation spring default after the network is known."""
        net = parse_network(self.network)
        if self.installation_spring is None and "k_i" in net.parameters and _top_series(net, "k_i"):
            self.installation_spring = "k_i"
        return self

    def bound(self, name: str, kind: str) -> tuple[float, float, float]:
        return self.bounds.get(name, KIND_BOUNDS[kind])


def _top_series(net, name: str) -> bool:
    """Is ``name`` a spring directly in the top-level series combination?"""
    from inerter.model.networks.tree import Combo, Element

    t = net.tree
    return (
        isinstance(t, Combo)
        and t.op == "series"
        and any(isinstance(c, Element) and c.name == name and c.kind == "spring" for c in t.children)
    )


def network_expression(text: str, *, file=None, field=None) -> str:
    """A layout name or an expression -> the canonical expression (validated)."""
    return parse_network(LAYOUTS.get(text, text), file=file, field=field).expression


def load_settings(
    node: ConfigNode | None, *, layout: str | None = None, tyre: str | None = None
) -> EstimateSettings:
    """Read an estimate config; ``layout`` and ``tyre`` (CLI options) override it."""
    s = EstimateSettings()
    if node is not None:
        if "network" in node:
            s.network = network_expression(node.string("network"), file=node.file, field="network")
        s.tyre = node.string("tyre", s.tyre, choices=TYRE_FITS)
        s.installation_spring = node.string("installation_spring", None)
        bn = node.sub("bands", {})
        for key, default in BANDS.items():
            raw = bn.quantities(key, "Hz", list(default), length=2, min=0.01)
            if raw[1] <= raw[0]:
                raise bn.error(key, f"band {raw} is empty", expected="[lower, upper] with lower < upper")
            s.bands[key] = (raw[0], raw[1])
        bn.done()
        fn = node.sub("fit", {})
        s.n_starts = fn.integer("n_starts", s.n_starts, min=1, max=200)
        s.seed = fn.integer("seed", s.seed, min=0)
        s.rel_se_flag = fn.quantity("rel_se_flag", "1", s.rel_se_flag, min=0.0)
        fn.done()
        s.liftoff_fraction = node.quantity("liftoff_fraction", "1", s.liftoff_fraction, min=0.0, max=1.0)
        s.points_per_decade = node.quantity("points_per_decade", "1", s.points_per_decade, min=5.0, max=400.0)
        net = parse_network(s.network)
        bd = node.sub("bounds", {})
        for key in bd.keys():
            if key not in net.kinds:
                raise bd.error(
                    key, "not a parameter of the network", expected="one of " + ", ".join(net.parameters)
                )
            v = bd.quantities(key, UNITS[net.kinds[key]], length=3, min=0.0)
            if not (0 < v[1] <= v[0] <= v[2]) or v[1] == v[2]:
                raise bd.error(
                    key, f"got {v}", expected="[initial, lower, upper] with 0 < lower <= initial <= upper"
                )
            s.bounds[key] = tuple(v)
        bd.done()
        for key in ("pitch_inertia", "roll_inertia"):
            val = node.quantity(key, "kg*m^2", None, min=0.0, strict_min=True)
            if val is not None:
                s.known[key] = val
        if "unsprung_mass" in node:
            un = node.sub("unsprung_mass")
            s.unsprung_mass = {ax: un.quantity(ax, "kg", min=0, strict_min=True) for ax in ("front", "rear")}
            un.done()
        node.done()
        if s.installation_spring is not None and not _top_series(net, s.installation_spring):
            raise node.error(
                "installation_spring",
                f"{s.installation_spring!r} is not a spring in series at the top of the network",
                expected="a top-level series spring such as k_i",
            )
    if layout is not None:
        s.network = network_expression(layout, field="--layout")
        s.installation_spring = None
    if tyre is not None:
        if tyre not in TYRE_FITS:
            from inerter.errors import InputError

            raise InputError(
                f"unknown tyre fit {tyre!r}", field="--tyre", expected="one of " + ", ".join(TYRE_FITS)
            )
        s.tyre = tyre
    return s.finish()
