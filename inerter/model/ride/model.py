"""The linear structure shared by every ride model: coordinates, elements, tyres, outputs.

A :class:`RideModel` is a set of generalised coordinates ``q`` (positive up: body
heave [m], pitch [rad] positive nose up, roll [rad] positive left side up, unsprung
displacements [m]) with a mass matrix, network *elements* between coordinates and
*tyre links* from an unsprung coordinate to a road input:

* element e: travel ``x_e = G_e q`` (compression positive), wheel-frame force
  ``F_e`` (compression positive), generalised force ``-G_e^T F_e``;
* tyre t: deflection ``x_t = r_i - q_u`` (compression positive, eq. 4.17 with the sign
  chosen so), dynamic force ``F_t`` (pushing the hub up), generalised force ``+F_t``
  on ``q_u``; ``weight`` counts identical tyres merged into one link (half car).

Equation of motion: ``M q'' = -sum_e G_e^T F_e + sum_t e_u(t) F_t``.

Outputs are linear in the *signals* ``s = [q, q'', F_e, F_t, r]``: each output name in
:data:`OUTPUTS` builds a matrix ``S`` (batch, channels, signals) with channel labels.
Wheel *stations* are the points outputs are reported at: the four corners of the full
car, the two axles of the half car (forces are axle totals there), the one corner of the
quarter car.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from inerter.errors import InputError
from inerter.model.tyres import VerticalTyre
from inerter.parameters.car import NetworkSpec


@dataclass
class Element:
    """A network between coordinates: travel ``G q`` [m], values in the wheel frame.

    ``k_inst`` (batch,) is the installation stiffness inside ``spec`` (series, wheel side;
    ``None`` if rigid) and ``ir`` (batch,) the installation ratio: the strut (damper-line)
    displacement is ``(G q - F / k_inst) / ir``.  ``digressive`` is ``None`` or the
    wheel-frame bilinear damper law ``(c_low, v_knee, c_high)``, each (batch,) [N s/m, m/s,
    N s/m], whose excess over ``c_low`` acts in parallel with the unit inside the installation
    spring, evaluated on the unit travel rate (time domain only; :mod:`.dampers`).
    """

    name: str
    G: np.ndarray
    spec: NetworkSpec
    ir: np.ndarray
    k_inst: np.ndarray | None = None
    digressive: tuple | None = None


@dataclass
class TyreLink:
    """A tyre between unsprung coordinate ``u`` and road input ``road`` (``weight`` tyres)."""

    name: str
    u: int
    road: int
    tyre: VerticalTyre
    weight: float
    static_load: np.ndarray  # (batch,) [N], all ``weight`` tyres together


@dataclass
class Station:
    """A wheel station: where body/hub accelerations, loads and travels are reported."""

    name: str
    u: int
    body: np.ndarray  # (batch, n_q): body displacement above the wheel = body @ q
    elements: list  # indices of the corner elements of this station
    tyres: list  # indices of its tyre links
    unsprung_mass: np.ndarray  # (batch,) [kg], all wheels of the station
    road: int
    axle: str  # "front" / "rear" ("" for the quarter car)


@dataclass
class RideModel:
    """A linear ride model (see the module docstring); build with :mod:`.builders`."""

    kind: str
    coords: tuple
    M: np.ndarray  # (batch, n_q, n_q) [kg, kg m^2]
    elements: list
    tyres: list
    stations: list
    inputs: tuple  # road input labels
    batch: int | None  # None: a single car (results carry no batch axis)
    extras: dict = field(default_factory=dict)

    @property
    def B(self) -> int:
        return self.batch or 1

    @property
    def n_q(self) -> int:
        return len(self.coords)

    @property
    def n_sig(self) -> int:
        return 2 * self.n_q + len(self.elements) + len(self.tyres) + len(self.inputs)

    def sig(self, part: str, i: int = 0) -> int:
        """Column of signal ``part`` ("q", "qdd", "F", "Ft", "r") number ``i``."""
        off = {
            "q": 0,
            "qdd": self.n_q,
            "F": 2 * self.n_q,
            "Ft": 2 * self.n_q + len(self.elements),
            "r": 2 * self.n_q + len(self.elements) + len(self.tyres),
        }
        return off[part] + i

    def coord(self, name: str) -> int:
        return self.coords.index(name)

    def output_matrix(self, names) -> tuple:
        """Stack the signal matrices of outputs ``names``.

        Returns
        -------
        S : ndarray (batch, channels, n_sig)
        blocks : dict name -> (slice, labels)
        """
        mats, blocks, i = [], {}, 0
        for name in names:
            if name not in OUTPUTS:
                raise InputError(
                    f"unknown ride output {name!r}", field="outputs", expected="one of " + ", ".join(OUTPUTS)
                )
            built = OUTPUTS[name](self)
            if built is None:
                raise InputError(
                    f"output {name!r} is not defined for the {self.kind} car",
                    field="outputs",
                    expected="one of " + ", ".join(self.available_outputs()),
                )
            labels, S = built
            mats.append(S)
            blocks[name] = (slice(i, i + len(labels)), tuple(labels))
            i += len(labels)
        return np.concatenate(mats, axis=1), blocks

    def available_outputs(self) -> list:
        return [k for k, f in OUTPUTS.items() if f(self) is not None]

    def take(self, sl: slice) -> RideModel:
        """The sub-batch ``sl`` of a batched model (rows of every batched array)."""
        if self.batch is None:
            return self
        cut = lambda x: x[sl] if isinstance(x, np.ndarray) and x.ndim >= 1 and x.shape[0] == self.B else x  # noqa: E731
        els = [
            dataclasses.replace(
                e,
                G=cut(e.G),
                ir=cut(e.ir),
                k_inst=None if e.k_inst is None else cut(e.k_inst),
                digressive=None if e.digressive is None else tuple(cut(d) for d in e.digressive),
                spec=NetworkSpec(
                    e.spec.expression,
                    {k: cut(np.asarray(v)) if np.ndim(v) else v for k, v in e.spec.values.items()},
                ),
            )
            for e in self.elements
        ]
        tys = [dataclasses.replace(t, static_load=cut(t.static_load)) for t in self.tyres]
        sts = [
            dataclasses.replace(st, body=cut(st.body), unsprung_mass=cut(st.unsprung_mass))
            for st in self.stations
        ]
        n = len(range(self.B)[sl])
        return RideModel(self.kind, self.coords, self.M[sl], els, tys, sts, self.inputs, n, dict(self.extras))

    def static_axle_loads(self) -> dict:
        """Static axle loads [N] (batch,) by axle name, from the tyre links."""
        out = {}
        for st in self.stations:
            if st.axle:
                out[st.axle] = out.get(st.axle, 0.0) + sum(self.tyres[t].static_load for t in st.tyres)
        return out


# -- output registry ---------------------------------------------------------------
OUTPUTS: dict = {}


def output(name: str):
    """Register an output builder ``f(model) -> (labels, S) or None``."""

    def deco(fn):
        OUTPUTS[name] = fn
        return fn

    return deco


def _zeros(m: RideModel, n: int) -> np.ndarray:
    return np.zeros((m.B, n, m.n_sig))


@output("body_acc")
def _body_acc(m):
    """Body acceleration above each wheel station [m/s^2]."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        S[:, i, m.n_q : 2 * m.n_q] = st.body
    return [st.name for st in m.stations], S


@output("hub_acc")
def _hub_acc(m):
    """Hub (unsprung) acceleration [m/s^2]."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        S[:, i, m.sig("qdd", st.u)] = 1.0
    return [st.name for st in m.stations], S


@output("cpl")
def _cpl(m):
    """Dynamic contact-patch load [N] (add the static load for the total)."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        for t in st.tyres:
            S[:, i, m.sig("Ft", t)] = 1.0
    return [st.name for st in m.stations], S


@output("tyre_deflection")
def _tyre_defl(m):
    """Dynamic tyre deflection r - q_u [m], compression positive (eq. 4.17)."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        S[:, i, m.sig("r", st.road)] = 1.0
        S[:, i, m.sig("q", st.u)] = -1.0
    return [st.name for st in m.stations], S


@output("wheel_travel")
def _wheel_travel(m):
    """Hub minus body displacement at the wheel [m], compression positive."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        S[:, i, m.sig("q", st.u)] += 1.0
        S[:, i, : m.n_q] -= st.body
    return [st.name for st in m.stations], S


@output("strut_disp")
def _strut(m):
    """Strut (damper-line) displacement [m]: (wheel travel - installation deflection) / IR."""
    S = _zeros(m, len(m.stations))
    for i, st in enumerate(m.stations):
        w = 1.0 / len(st.elements)
        for e in st.elements:
            el = m.elements[e]
            S[:, i, : m.n_q] += w * el.G / el.ir[:, None]
            if el.k_inst is not None:
                S[:, i, m.sig("F", e)] -= w / (el.k_inst * el.ir)
    return [st.name for st in m.stations], S


@output("susp_force")
def _susp_force(m):
    """Total suspension force at the wheel [N], compression positive: CPL - m_u x_u''.

    This is -F_susp of eq. (4.14)/(5.2); it includes the heave and anti-roll elements.
    """
    labels, S = _cpl(m)
    for i, st in enumerate(m.stations):
        S[:, i, m.sig("qdd", st.u)] -= st.unsprung_mass
    return labels, S


def _axle_rows(m):
    rows = {}
    for st in m.stations:
        if st.axle:
            rows.setdefault(st.axle, []).append(st)
    return rows


@output("ride_height")
def _ride_height(m):
    """Dynamic ride height per axle [m], eq. (4.22): body displacement minus road input."""
    rows = _axle_rows(m)
    if not rows:
        return None
    S = _zeros(m, len(rows))
    for i, sts in enumerate(rows.values()):
        for st in sts:
            S[:, i, : m.n_q] += st.body / len(sts)
            S[:, i, m.sig("r", st.road)] -= 1.0 / len(sts)
    return list(rows), S


@output("heave_acc")
def _heave_acc(m):
    """Body (CoG) vertical acceleration [m/s^2]; a body point (x fwd, y left) [m] from the CoG
    accelerates as heave_acc + x pitch_acc + y roll_acc (accelerometers off the wheel axis)."""
    name = "heave" if "heave" in m.coords else "body"
    S = _zeros(m, 1)
    S[:, 0, m.sig("qdd", m.coord(name))] = 1.0
    return ["cog"], S


@output("pitch_acc")
def _pitch_acc(m):
    """Pitch acceleration [rad/s^2], positive nose up."""
    if "pitch" not in m.coords:
        return None
    S = _zeros(m, 1)
    S[:, 0, m.sig("qdd", m.coord("pitch"))] = 1.0
    return ["pitch"], S


@output("roll_acc")
def _roll_acc(m):
    """Roll acceleration [rad/s^2], positive left side up."""
    if "roll" not in m.coords:
        return None
    S = _zeros(m, 1)
    S[:, 0, m.sig("qdd", m.coord("roll"))] = 1.0
    return ["roll"], S


@output("wdist")
def _wdist(m):
    """Dynamic front weight distribution variation [%], eq. (4.23) linearised about static.

    d(100 F_F / (F_F + F_R)) = 100 (dF_F W_R - dF_R W_F) / W^2.  The time-domain
    simulation reports the exact eq. (4.23) of the total loads instead.
    """
    rows = _axle_rows(m)
    if set(rows) != {"front", "rear"}:
        return None
    W = m.static_axle_loads()
    tot = W["front"] + W["rear"]
    S = _zeros(m, 1)
    for axle, coef in (("front", 100 * W["rear"] / tot**2), ("rear", -100 * W["front"] / tot**2)):
        for st in rows[axle]:
            for t in st.tyres:
                S[:, 0, m.sig("Ft", t)] += coef
    return ["front"], S


__all__ = ["OUTPUTS", "Element", "RideModel", "Station", "TyreLink", "output"]
