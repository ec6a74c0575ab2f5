"""Car parameter sets: everything the ride models need, loaded once at the unit boundary.

A :class:`CarParameters` holds (SI units throughout)

* sprung mass [kg], pitch and roll inertia [kg m^2], CoG position ``a`` (to the front
  axle) and ``b`` (to the rear axle) [m], front and rear track [m];
* four :class:`Corner` s (``FL, FR, RL, RR``): unsprung mass [kg], installation ratio
  ``IR = wheel travel / damper-line travel`` [-], suspension :class:`NetworkSpec`
  (expression + values), optional installation stiffness [N/m] (a spring in series
  between the wheel and the strut), vertical :class:`TyreSpec` (registry name + params),
  optional static contact-patch load [N];
* two :class:`Axle` s (``front, rear``): optional heave (third) element network acting
  on the axle's mean wheel travel, its installation ratio, and the anti-roll stiffness;
* optionally a :class:`SprungSubmass` (thesis fig. 5-4: a driver/engine/chassis mode) and
  per corner a :class:`DigressiveDamper` (bilinear damper force above a knee velocity).

Sprung submass.  ``sprung_mass``, ``pitch_inertia``, ``roll_inertia`` and the CoG (``a``,
``b``) always describe the *whole* sprung mass with the submass locked to it (what the
static corner weights and the low-frequency rig modes measure), so static loads do not
change when a submass is added.  The ride models make the submass (mass m at x ahead of
and y left of that CoG, on a spring k and damper c to the body point above it) an extra
coordinate; the rigid body keeps the rest: its mass matrix about the CoG is the declared
``diag(M, I_pitch, I_roll)`` minus the locked point mass ``m t t^T``, t = (1, x, y)
(so the body must keep a positive-definite matrix: M > m, I_pitch > m x^2, ...).

Digressive damper.  ``Corner.digressive = DigressiveDamper(c_low, v_knee, c_high)``: a
bilinear damper characteristic, force ``c_low v`` for ``|v| <= v_knee`` and
``sign(v) (c_low v_knee + c_high (|v| - v_knee))`` above.  ``v`` is the travel rate of
the unit (the corner network, inside a ``Corner.installation_stiffness``): the wheel
travel rate minus the installation spring's deflection rate, divided by IR in the strut
frame, i.e. the damper-line velocity when the damper sits directly across the unit (type
1); behind a top mount it is an approximation (as in the virtual rig and refine, which use
the wheel travel rate).  The excess force acts inside the installation spring, in parallel
with the unit (:mod:`inerter.model.ride.dampers`).  It does not add a second damper: the
network keeps its
main damper (whose value is the low-speed rate, so ``c_low`` should equal it, e.g.
``c_s``), and the models add only the excess ``bilinear(v) - c_low v`` in parallel with
the network, i.e. the bilinear law *replaces the main damper's force above the knee*.
The excess is zero below the knee, so FRFs (small amplitude) use the network as it is
(rate ``c_low``); the time-domain simulation adds the excess as a nonlinear correction.
Values are in the car's ``network_frame`` like the network's: wheel rates and a wheel
travel velocity (``wheel``) or component rates and a damper-line velocity (``strut``).

Frames.  ``network_frame="wheel"`` (default, the thesis convention: Table 5-11 lists
wheel rates, e.g. k_s = 38 N/mm for a 500 lbf/in spring) means network values act at
the wheel.  ``network_frame="strut"`` means they are the component rates on the damper
line; the ride model then divides every value by IR^2 (a network admittance is
homogeneous of degree one in its element values, so this is exact).  Heave elements use
their own ``heave_installation_ratio`` the same way.

Anti-roll stiffness ``k_ar`` [N/m] is the wheel rate it adds in pure roll: wheel forces
``+-k_ar (x_L - x_R)/2``; zero in heave.  The heave element acts on the axle heave
travel ``(x_L + x_R)/2`` and its wheel-frame force is shared equally by the two wheels,
so its wheel-frame stiffness is the axle heave rate.

Batches.  Every number except tyre parameters may be an array of shape ``(batch,)``
(one car per row, e.g. 1000 damper/inerter designs for the optimiser);
:attr:`CarParameters.batch_size` is ``None`` for a single car.  Use
:meth:`CarParameters.with_network_values` to make such a batch.

YAML (``CarParameters.from_config``)::

    name: thesis test car
    source: "thesis tables 5-7, 5-8, 5-11"
    sprung_mass: 250 kg
    pitch_inertia: 30.5 kg*m^2
    roll_inertia: 28 kg*m^2
    wheelbase: 1565 mm                 # with front_weight_distribution (eq. 4.5-4.6),
    front_weight_distribution: 50.5 %  # or give cog_to_front_axle (a) instead
    track_front: 1320 mm
    track_rear: 1210 mm
    network_frame: wheel               # or strut
    axles:
      front:                           # defaults for FL and FR
        unsprung_mass: 14 kg
        installation_ratio: 1.52
        installation_stiffness: 1225 kN/m     # optional
        network: {layout: type2, values: {k_s: 38 N/mm, ...}}   # or expression: "..."
        tyre: {model: exponential, params: {a: 171000 N/m, ...}}
        static_corner_load: 1300 N     # optional; default from masses and CoG
        heave: {expression: "parallel(k_h, c_h)", values: {...}}  # optional
        heave_installation_ratio: 1.0  # optional
        anti_roll_stiffness: 0 N/mm    # optional
        digressive: {c_low: 1.2 N*s/mm, v_knee: 0.1 m/s, c_high: 0.6 N*s/mm}  # optional
      rear: {...}
    sprung_submass:                    # optional (fig. 5-4)
      {mass: 12 kg, stiffness: 110 N/mm, damping: 400 N*s/m, x: 0.2 m, y: 0 m}
    corners:                           # optional per-corner overrides of the axle values
      FL: {unsprung_mass: 14.5 kg}

HDF5: :meth:`CarParameters.to_tree` / :meth:`CarParameters.from_tree` give a nested dict
for :func:`inerter.artefact.write_tree` / :func:`read_tree` (the inerter-params/1 file
stores it under ``/car``).

The parts (networks, tyres, dampers, submasses, corners, axles) live in
:mod:`inerter.parameters.specs` and are re-exported here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from inerter.config import ConfigNode, load_yaml
from inerter.errors import InputError
from inerter.model.tyres import VerticalTyre
from inerter.parameters.specs import (
    AXLES,
    CORNERS,
    Axle,
    Corner,
    DigressiveDamper,
    G,
    NetworkSpec,
    SprungSubmass,
    TyreSpec,
    _batch,
    _value,
    split_series_spring,
)

_SCALARS = ("sprung_mass", "pitch_inertia", "roll_inertia", "a", "b", "track_front", "track_rear")


@dataclass(frozen=True)
class CarParameters:
    """A car for the ride models (see the module docstring for conventions)."""

    sprung_mass: float | np.ndarray
    pitch_inertia: float | np.ndarray
    roll_inertia: float | np.ndarray
    a: float | np.ndarray
    b: float | np.ndarray
    track_front: float | np.ndarray
    track_rear: float | np.ndarray
    corners: Mapping[str, Corner]
    axles: Mapping[str, Axle] = field(default_factory=lambda: {"front": Axle(), "rear": Axle()})
    network_frame: str = "wheel"
    name: str = ""
    source: str = ""
    sprung_submass: SprungSubmass | None = None

    def __post_init__(self) -> None:
        if set(self.corners) != set(CORNERS):
            raise InputError(f"corners {sorted(self.corners)}", field="corners", expected="FL, FR, RL, RR")
        if set(self.axles) != set(AXLES):
            raise InputError(f"axles {sorted(self.axles)}", field="axles", expected="front, rear")
        if self.network_frame not in ("wheel", "strut"):
            raise InputError(
                f"unknown frame {self.network_frame!r}", field="network_frame", expected="wheel or strut"
            )
        self.batch_size  # noqa: B018  (validates batch consistency)
        self._check_ranges()

    def _check_ranges(self) -> None:
        """Physical ranges (also for sets built in code or read from files of other tools)."""
        checks = [
            (k, getattr(self, k), "> 0")
            for k in ("sprung_mass", "pitch_inertia", "roll_inertia", "track_front", "track_rear")
        ]
        checks += [("a", self.a, ">= 0"), ("b", self.b, ">= 0"), ("wheelbase", self.a + self.b, "> 0")]
        for name, c in self.corners.items():
            checks += [
                (f"corners.{name}.unsprung_mass", c.unsprung_mass, "> 0"),
                (f"corners.{name}.installation_ratio", c.installation_ratio, "> 0"),
            ]
            if c.installation_stiffness is not None:
                checks.append((f"corners.{name}.installation_stiffness", c.installation_stiffness, "> 0"))
            if c.static_load is not None:
                checks.append((f"corners.{name}.static_load", c.static_load, ">= 0"))
            checks += [(f"corners.{name}.network.values.{k}", v, ">= 0") for k, v in c.network.values.items()]
            if c.digressive is not None:
                d = c.digressive
                checks += [
                    (f"corners.{name}.digressive.c_low", d.c_low, ">= 0"),
                    (f"corners.{name}.digressive.v_knee", d.v_knee, "> 0"),
                    (f"corners.{name}.digressive.c_high", d.c_high, ">= 0"),
                ]
        for name, ax in self.axles.items():
            checks += [
                (f"axles.{name}.heave_installation_ratio", ax.heave_installation_ratio, "> 0"),
                (f"axles.{name}.anti_roll_stiffness", ax.anti_roll_stiffness, ">= 0"),
            ]
        sub = self.sprung_submass
        if sub is not None:
            checks += [
                ("sprung_submass.mass", sub.mass, "> 0"),
                ("sprung_submass.stiffness", sub.stiffness, "> 0"),
                ("sprung_submass.damping", sub.damping, ">= 0"),
                ("sprung_submass.x", sub.x, "finite"),
                ("sprung_submass.y", sub.y, "finite"),
            ]
        for field_, value, rule in checks:
            arr = np.asarray(value, dtype=float)
            bad = ~np.isfinite(arr)
            if rule != "finite":
                bad |= (arr <= 0) if rule == "> 0" else (arr < 0)
            if np.any(bad):
                raise InputError(
                    f"value {float(arr[bad].ravel()[0]):g} out of range",
                    field=field_,
                    expected=f"a finite number {rule}" if rule != "finite" else "a finite number",
                )
        if sub is not None:
            eig = np.linalg.eigvalsh(self.body_mass_matrix())
            if np.any(eig[..., 0] <= 0):
                raise InputError(
                    "the submass leaves the rigid body without positive mass/inertia",
                    field="sprung_submass",
                    expected="mass < sprung_mass, m x^2 < pitch_inertia, m y^2 < roll_inertia",
                )

    def body_mass_matrix(self) -> np.ndarray:
        """Mass matrix of the rigid body about the sprung CoG in (heave, pitch, roll),
        batch + (3, 3) [kg, kg m, kg m^2]: ``diag(M, I_p, I_r) - m t t^T``, t = (1, x, y)
        with the submass m at (x, y) (zero without a submass; module docstring)."""
        n = self.batch_size
        shape = (n,) if n else ()
        bc = lambda v: np.broadcast_to(np.asarray(v, dtype=float), shape)  # noqa: E731
        out = np.zeros(shape + (3, 3))
        out[..., 0, 0], out[..., 1, 1], out[..., 2, 2] = (
            bc(self.sprung_mass),
            bc(self.pitch_inertia),
            bc(self.roll_inertia),
        )
        sub = self.sprung_submass
        if sub is not None:
            t = np.stack([bc(1.0), bc(sub.x), bc(sub.y)], axis=-1)
            out -= bc(sub.mass)[..., None, None] * t[..., :, None] * t[..., None, :]
        return out

    # -- derived quantities ------------------------------------------------
    @property
    def wheelbase(self):
        """a + b [m]."""
        return self.a + self.b

    @property
    def batch_size(self) -> int | None:
        """Number of cars in the batch, or ``None`` for a single car."""
        vals = [getattr(self, k) for k in _SCALARS]
        for c in self.corners.values():
            vals += [
                c.unsprung_mass,
                c.installation_ratio,
                c.installation_stiffness,
                c.static_load,
                *c.network.values.values(),
                *(c.digressive.to_tree().values() if c.digressive is not None else ()),
            ]
        for ax in self.axles.values():
            vals += [ax.heave_installation_ratio, ax.anti_roll_stiffness]
            if ax.heave is not None:
                vals += list(ax.heave.values.values())
        if self.sprung_submass is not None:
            vals += list(self.sprung_submass.to_tree().values())
        return _batch(vals)

    def corner_x(self, corner: str):
        """Longitudinal position of a corner's wheel from the CoG, forward positive [m]."""
        return self.a if corner[0] == "F" else -self.b

    def corner_y(self, corner: str):
        """Lateral position of a corner's wheel from the CoG, left positive [m]."""
        t = self.track_front if corner[0] == "F" else self.track_rear
        return 0.5 * t if corner[1] == "L" else -0.5 * t

    def static_loads(self) -> np.ndarray:
        """Static contact-patch loads [N], shape batch + (4,) in ``CORNERS`` order.

        A corner's ``static_load`` if given; otherwise the sprung weight shared by the
        lever rule (front axle M g b / l, eq. 4.5-4.6 inverted), half per wheel, plus
        the corner's unsprung weight.
        """
        out = []
        for name in CORNERS:
            c = self.corners[name]
            if c.static_load is not None:
                out.append(np.asarray(c.static_load, dtype=float))
                continue
            share = (self.b if name[0] == "F" else self.a) / self.wheelbase
            out.append(np.asarray(0.5 * self.sprung_mass * G * share + c.unsprung_mass * G))
        n = self.batch_size
        return np.stack([np.broadcast_to(o, (n,) if n else ()) for o in out], axis=-1)

    def tyre(self, corner: str) -> VerticalTyre:
        return self.corners[corner].tyre.make()

    # -- batches -----------------------------------------------------------
    def with_network_values(self, corners=CORNERS, **values) -> CarParameters:
        """A copy whose corner networks (``corners``: names or "front"/"rear") get new values.

        ``car.with_network_values("front", c_s=np.linspace(700, 3500, 100))`` makes a
        batch of 100 cars differing in the front damper rate.
        """
        if isinstance(corners, str):
            corners = {"front": ("FL", "FR"), "rear": ("RL", "RR")}.get(corners, (corners,))
        new = dict(self.corners)
        for name in corners:
            if name not in CORNERS:
                raise InputError(f"unknown corner {name!r}", field="corners", expected="FL, FR, RL, RR")
            c = new[name]
            unknown = set(values) - set(c.network.values)
            if unknown:
                raise InputError(
                    f"{sorted(unknown)} not in {c.network.expression!r}",
                    field="values",
                    expected="parameters of the corner network",
                )
            vals = {**c.network.values, **{k: _value(v, k) for k, v in values.items()}}
            new[name] = dataclasses.replace(c, network=NetworkSpec(c.network.expression, vals))
        return dataclasses.replace(self, corners=new)

    def replace(self, **changes) -> CarParameters:
        """``dataclasses.replace`` (e.g. ``car.replace(sprung_mass=np.array([240., 260.]))``)."""
        return dataclasses.replace(self, **changes)

    # -- HDF5 tree -----------------------------------------------------------
    def to_tree(self) -> dict:
        """Nested dict for :func:`inerter.artefact.write_tree` (``None`` stored as "null")."""
        out = {k: getattr(self, k) for k in _SCALARS}
        out.update(
            name=self.name,
            source=self.source,
            network_frame=self.network_frame,
            corners={k: c.to_tree() for k, c in self.corners.items()},
            axles={k: a.to_tree() for k, a in self.axles.items()},
        )
        if self.sprung_submass is not None:
            out["sprung_submass"] = self.sprung_submass.to_tree()
        return out

    @classmethod
    def from_tree(cls, tree: Mapping, *, file=None) -> CarParameters:
        """Inverse of :meth:`to_tree`; a missing key is an :class:`InputError` naming it."""
        try:
            return cls(
                **{k: _value(tree[k], k) for k in _SCALARS},
                corners={k: Corner.from_tree(tree["corners"][k]) for k in CORNERS},
                axles={k: Axle.from_tree(tree["axles"][k]) for k in AXLES},
                network_frame=str(tree.get("network_frame", "wheel")),
                name=str(tree.get("name", "")),
                source=str(tree.get("source", "")),
                sprung_submass=(
                    SprungSubmass.from_tree(tree["sprung_submass"])
                    if isinstance(tree.get("sprung_submass"), Mapping)
                    else None
                ),
            )
        except KeyError as exc:
            raise InputError(
                f"missing {exc.args[0]!r}",
                file=file,
                field="car",
                expected="a car parameter tree (CarParameters.to_tree)",
            ) from None
        except InputError as err:
            raise InputError(
                err.message, file=file, field=f"car.{err.field}", expected=err.expected
            ) from None

    # -- YAML ----------------------------------------------------------------
    @classmethod
    def load(cls, path: str | Path) -> CarParameters:
        """Load a car YAML file (see the module docstring)."""
        node, _ = load_yaml(path)
        return cls.from_config(node)

    @classmethod
    def from_config(cls, node: ConfigNode) -> CarParameters:
        """Build from a ConfigNode; unit strings accepted, unknown keys are errors."""
        from inerter.parameters.car_config import car_from_config

        return car_from_config(cls, node)


__all__ = ["AXLES", "CORNERS", "G", "Axle", "CarParameters", "Corner", "DigressiveDamper", "NetworkSpec",
           "SprungSubmass", "TyreSpec", "split_series_spring"]
