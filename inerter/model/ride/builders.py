"""Build quarter (2 DOF), half (4 DOF, pitch plane) and full (7 DOF) car ride models.

>>> car = CarParameters.load("configs/cars/thesis_test_car.yaml")
>>> full_car(car)        # heave, pitch, roll, 4 unsprung; inputs FL, FR, RL, RR posts
>>> half_car(car)        # heave, pitch, 2 unsprung; inputs front, rear posts
>>> quarter_car(car, "RL")

Lumped-parameter models (thesis section 5.3): one rigid sprung body that heaves, pitches
and rolls about its CoG, unsprung masses moving vertically, massless networks and tyres.
The half car is the full car with left and right wheels of an axle moving together
(symmetric inputs, thesis section 5.3.2): both corners' networks act on the axle travel
(merged into one element of twice the admittance when identical) and the unsprung mass
is the axle's.  Its station outputs are axle totals for forces (CPL, suspension force).
"""

from __future__ import annotations

import numpy as np

from inerter.errors import InputError
from inerter.model.ride.model import Element, RideModel, Station, TyreLink
from inerter.parameters.car import CORNERS, CarParameters, Corner, G, NetworkSpec, SprungSubmass, TyreSpec

_INST = "k_installation"


def _b(x, B: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(x, dtype=float), (B,)).copy()


def corner_element(car: CarParameters, corner: str, G_row: np.ndarray, weight: float = 1.0) -> Element:
    """The wheel-frame element of a corner: frame conversion and installation spring applied."""
    return _element(corner, car.corners[corner], car.network_frame, G_row, car.batch_size or 1, weight)


def _element(name: str, c: Corner, frame: str, G_row, B: int, weight: float = 1.0) -> Element:
    ir = _b(c.installation_ratio, B)
    spec = c.network
    if frame == "strut":  # admittance is homogeneous of degree 1 in the element values
        spec = spec.scaled(1.0 / np.asarray(c.installation_ratio, dtype=float) ** 2)
    k_inst = None
    if c.installation_stiffness is not None:
        if _INST in spec.values:
            raise InputError(
                f"parameter name {_INST!r} is reserved",
                field=f"corners.{name}.network",
                expected="another name (the installation spring is added by the model)",
            )
        spec = NetworkSpec(
            f"series({_INST}, {spec.expression})", {_INST: c.installation_stiffness, **spec.values}
        )
        k_inst = _b(c.installation_stiffness, B) * weight
    if weight != 1.0:
        spec = spec.scaled(weight)
    return Element(name, np.asarray(G_row, dtype=float), spec, ir, k_inst, _digressive(c, frame, B, weight))


def _digressive(c: Corner, frame: str, B: int, weight: float):
    """The corner's bilinear damper law in the wheel frame, (c_low, v_knee, c_high) (B,) each.

    Strut frame: rates / IR^2 and the knee velocity (damper line) times IR (wheel travel
    rate = IR x damper-line rate); ``weight`` identical corners merged multiply the rates."""
    d = c.digressive
    if d is None:
        return None
    ir = _b(c.installation_ratio, B)
    scale = (1.0 / ir**2 if frame == "strut" else np.ones(B)) * weight
    knee = _b(d.v_knee, B) * (ir if frame == "strut" else 1.0)
    return (_b(d.c_low, B) * scale, knee, _b(d.c_high, B) * scale)


def submass_element(sub: SprungSubmass, body_row: np.ndarray, B: int, share=1.0) -> Element:
    """The spring-damper between the submass coordinate and the body point above it.

    ``body_row`` (B, n_q): submass coordinate minus the body point's displacement, i.e.
    the element travel (extension positive); ``share`` scales k and c (quarter car)."""
    spec = NetworkSpec(
        "parallel(k_submass, c_submass)",
        {"k_submass": _b(sub.stiffness, B) * share, "c_submass": _b(sub.damping, B) * share},
    )
    return Element("submass", np.asarray(body_row, dtype=float), spec, np.ones(B))


def _add_submass(car: CarParameters, M: np.ndarray, roll: bool, B: int) -> tuple:
    """Rigid-body block of ``M`` from :meth:`CarParameters.body_mass_matrix` (pitch-plane
    part without ``roll``), plus the submass coordinate: returns (M, element or None).

    ``M`` (B, n_q, n_q) has the body coordinates first (heave, pitch[, roll]); the submass,
    when present, is the last coordinate (already allocated by the caller)."""
    nb = 3 if roll else 2
    Mb = np.broadcast_to(car.body_mass_matrix(), (B, 3, 3))[:, :nb, :nb]
    M[:, :nb, :nb] = Mb
    sub = car.sprung_submass
    if sub is None:
        return M, None
    nq = M.shape[1]
    M[:, nq - 1, nq - 1] = _b(sub.mass, B)
    row = np.zeros((B, nq))
    row[:, nq - 1] = 1.0
    row[:, 0] = -1.0
    row[:, 1] = -_b(sub.x, B)
    if roll:
        row[:, 2] = -_b(sub.y, B)
    return M, submass_element(sub, row, B)


def _same(c1: Corner, c2: Corner) -> bool:
    if c1.network.expression != c2.network.expression or c1.tyre != c2.tyre:
        return False
    if (c1.digressive is None) != (c2.digressive is None):
        return False
    pairs = [
        (c1.installation_ratio, c2.installation_ratio),
        (c1.installation_stiffness, c2.installation_stiffness),
    ]
    if c1.digressive is not None:
        pairs += list(zip(c1.digressive.to_tree().values(), c2.digressive.to_tree().values(), strict=True))
    pairs += [(c1.network.values[k], c2.network.values[k]) for k in c1.network.values]
    for x, y in pairs:
        if (x is None) != (y is None):
            return False
        if x is not None and not np.array_equal(np.asarray(x), np.asarray(y)):
            return False
    return True


def _heave_and_arb(car, axle: str, G_heave, G_roll, B: int, name: str) -> list:
    """Heave (third) element on the mean travel and anti-roll spring on the half difference."""
    ax = car.axles[axle]
    out = []
    if ax.heave is not None:
        spec = ax.heave
        if car.network_frame == "strut":
            spec = spec.scaled(1.0 / np.asarray(ax.heave_installation_ratio, dtype=float) ** 2)
        out.append(Element(f"{name}_heave", G_heave, spec, _b(ax.heave_installation_ratio, B)))
    if G_roll is not None and np.any(np.asarray(ax.anti_roll_stiffness) != 0):
        # V = k_ar (x_L - x_R)^2 / 4 = (2 k_ar) ((x_L - x_R)/2)^2 / 2
        spec = NetworkSpec("k_ar", {"k_ar": 2.0 * np.asarray(ax.anti_roll_stiffness, dtype=float)})
        out.append(Element(f"{name}_arb", G_roll, spec, np.ones(B)))
    return out


def _tyre(name, c: Corner, u, road, weight, load, B) -> TyreLink:
    return TyreLink(name, u, road, c.tyre.make(), weight, _b(load, B))


def full_car(car: CarParameters) -> RideModel:
    """7-DOF full car: heave, pitch, roll and four unsprung masses; four post inputs.

    Parameters
    ----------
    car : CarParameters
        A car or a batch of cars (SI).

    Returns
    -------
    RideModel
        Coordinates ``heave`` [m], ``pitch`` [rad, nose up], ``roll`` [rad, left up],
        ``unsprung_FL..RR`` [m]; inputs (posts) ``FL, FR, RL, RR``; stations ``FL..RR``
        (axles front/rear).  Elements: the four corners, then per axle the heave element
        on the mean wheel travel and the anti-roll spring on the half difference.  With a
        ``sprung_submass`` a last coordinate ``submass`` [m] and a last element (its spring
        and damper to the body point above it); the rigid body then has
        :meth:`~inerter.parameters.car.CarParameters.body_mass_matrix`.
    """
    B = car.batch_size or 1
    coords = ("heave", "pitch", "roll") + tuple(f"unsprung_{c}" for c in CORNERS)
    coords += ("submass",) if car.sprung_submass is not None else ()
    nq = len(coords)
    M, sub_el = _add_submass(car, np.zeros((B, nq, nq)), True, B)
    loads = np.broadcast_to(car.static_loads(), (B, 4))
    elements, tyres, stations, body, Gs = [], [], [], {}, {}
    for i, name in enumerate(CORNERS):
        c = car.corners[name]
        u = 3 + i
        M[:, u, u] = _b(c.unsprung_mass, B)
        row = np.zeros((B, nq))
        row[:, 0], row[:, 1], row[:, 2] = 1.0, _b(car.corner_x(name), B), _b(car.corner_y(name), B)
        Grow = -row.copy()
        Grow[:, u] += 1.0
        body[name], Gs[name] = row, Grow
        elements.append(corner_element(car, name, Grow))
        tyres.append(_tyre(name, c, u, i, 1.0, loads[:, i], B))
        stations.append(
            Station(name, u, row, [i], [i], _b(c.unsprung_mass, B), i, "front" if name[0] == "F" else "rear")
        )
    for axle, (L, R) in (("front", ("FL", "FR")), ("rear", ("RL", "RR"))):
        elements += _heave_and_arb(car, axle, 0.5 * (Gs[L] + Gs[R]), 0.5 * (Gs[L] - Gs[R]), B, axle)
    elements += [sub_el] if sub_el is not None else []
    return RideModel("full", coords, M, elements, tyres, stations, CORNERS, car.batch_size)


def half_car(car: CarParameters) -> RideModel:
    """4-DOF half car in the pitch plane: heave, pitch, front and rear axle unsprung masses.

    Parameters
    ----------
    car : CarParameters
        A car or a batch of cars (SI); left and right corners are both used.

    Returns
    -------
    RideModel
        Coordinates ``heave`` [m], ``pitch`` [rad, nose up], ``unsprung_front/rear`` [m];
        inputs (posts) ``front, rear``; stations ``front, rear`` whose forces (``cpl``,
        ``susp_force``) are axle totals.  Identical left/right corners are merged into one
        element of twice the admittance (exact); anti-roll stiffness has no effect.  A
        ``sprung_submass`` adds a last coordinate ``submass`` (its lateral position unused).
    """
    B = car.batch_size or 1
    coords = ("heave", "pitch", "unsprung_front", "unsprung_rear")
    coords += ("submass",) if car.sprung_submass is not None else ()
    nq = len(coords)
    M, sub_el = _add_submass(car, np.zeros((B, nq, nq)), False, B)
    loads = np.broadcast_to(car.static_loads(), (B, 4))
    elements, tyres, stations = [], [], []
    for k, (axle, pair, x) in enumerate(
        (("front", ("FL", "FR"), car.a), ("rear", ("RL", "RR"), -np.asarray(car.b)))
    ):
        u = 2 + k
        c1, c2 = (car.corners[p] for p in pair)
        m_u = _b(c1.unsprung_mass, B) + _b(c2.unsprung_mass, B)
        M[:, u, u] = m_u
        row = np.zeros((B, nq))
        row[:, 0], row[:, 1] = 1.0, _b(x, B)
        Grow = -row.copy()
        Grow[:, u] += 1.0
        i0, t0 = len(elements), len(tyres)
        load = loads[:, CORNERS.index(pair[0])] + loads[:, CORNERS.index(pair[1])]
        if _same(c1, c2):
            elements.append(_element(axle, c1, car.network_frame, Grow, B, weight=2.0))
            tyres.append(_tyre(axle, c1, u, k, 2.0, load, B))
        else:
            for p, c in zip(pair, (c1, c2), strict=True):
                elements.append(_element(p, c, car.network_frame, Grow, B))
                tyres.append(_tyre(p, c, u, k, 1.0, loads[:, CORNERS.index(p)], B))
        stations.append(
            Station(axle, u, row, list(range(i0, len(elements))), list(range(t0, len(tyres))), m_u, k, axle)
        )
        elements += _heave_and_arb(car, axle, Grow, None, B, axle)
    elements += [sub_el] if sub_el is not None else []
    return RideModel("half", coords, M, elements, tyres, stations, ("front", "rear"), car.batch_size)


def quarter_car(car: CarParameters, corner: str = "FL") -> RideModel:
    """2-DOF quarter car of one corner: the corner's share of the sprung mass on its network.

    Parameters
    ----------
    car : CarParameters
        A car or a batch of cars (SI).
    corner : str
        ``FL``, ``FR``, ``RL`` or ``RR``.

    Returns
    -------
    RideModel
        Coordinates ``body``, ``unsprung`` [m]; one input ``post``; one station.  The
        sprung mass is the corner's static load / g minus its unsprung mass (by default the
        lever-rule share ``M b / (2 l)`` for a front corner); heave and anti-roll elements
        are not part of a quarter car.  A ``sprung_submass`` enters with the corner's share
        ``m_s / M`` of its mass, stiffness and damping (same frequency and damping ratio) as
        a third coordinate ``submass``; the body keeps ``m_s`` minus that mass.
    """
    if corner not in CORNERS:
        raise InputError(
            f"unknown corner {corner!r}", field="corner", expected="one of " + ", ".join(CORNERS)
        )
    c = car.corners[corner]
    load = car.static_loads()[..., CORNERS.index(corner)]
    m_s = load / G - np.asarray(c.unsprung_mass, dtype=float)
    share = m_s / np.asarray(car.sprung_mass, dtype=float)
    return _quarter(m_s, c, car.network_frame, load, car.batch_size, corner, car.sprung_submass, share)


def quarter_car_model(
    sprung_mass,
    unsprung_mass,
    network: NetworkSpec,
    tyre: TyreSpec,
    *,
    installation_ratio=1.0,
    installation_stiffness=None,
    static_load=None,
    network_frame: str = "wheel",
    submass: SprungSubmass | None = None,
    digressive=None,
) -> RideModel:
    """A quarter car from explicit values.

    Parameters
    ----------
    sprung_mass, unsprung_mass : float or array (batch,)
        [kg].
    network : NetworkSpec
        Suspension network (values [N/m, N s/m, kg], floats or (batch,) arrays).
    tyre : TyreSpec
        Vertical tyre (registry name and parameters).
    installation_ratio : float or array
        Wheel / damper-line travel [-] (strut displacement output; network frame).
    installation_stiffness : float or array, optional
        Series installation spring at the wheel [N/m].
    static_load : float or array, optional
        Static contact-patch load [N] for lift-off (default (m_s + m_u) g).
    network_frame : str
        ``"wheel"`` or ``"strut"`` (values divided by IR^2).
    submass : SprungSubmass, optional
        A secondary mass on a spring and damper to the body (its x, y unused); it is part
        of ``sprung_mass`` (the body keeps ``sprung_mass - submass.mass``).
    digressive : DigressiveDamper, optional
        Bilinear damper law of the corner (see :mod:`inerter.parameters.car`).

    Returns
    -------
    RideModel
    """
    c = Corner(unsprung_mass, installation_ratio, network, tyre, installation_stiffness, None, digressive)
    vals = [
        sprung_mass,
        unsprung_mass,
        installation_ratio,
        installation_stiffness,
        static_load,
        *network.values.values(),
        *(submass.to_tree().values() if submass is not None else ()),
        *(digressive.to_tree().values() if digressive is not None else ()),
    ]
    sizes = {np.asarray(v).shape[0] for v in vals if v is not None and np.ndim(v) == 1}
    if len(sizes) > 1:
        raise InputError(f"batch sizes {sorted(sizes)} differ", field="batch", expected="one batch size")
    batch = sizes.pop() if sizes else None
    load = (np.asarray(sprung_mass) + np.asarray(unsprung_mass)) * G if static_load is None else static_load
    return _quarter(sprung_mass, c, network_frame, load, batch, "corner", submass, 1.0)


def _quarter(m_s, c: Corner, frame: str, load, batch, name: str, sub=None, share=1.0) -> RideModel:
    B = batch or 1
    nq = 3 if sub is not None else 2
    M = np.zeros((B, nq, nq))
    M[:, 0, 0] = _b(m_s, B)
    M[:, 1, 1] = _b(c.unsprung_mass, B)
    extra = []
    if sub is not None:
        m_sub = _b(sub.mass, B) * _b(share, B)
        M[:, 0, 0] -= m_sub
        M[:, 2, 2] = m_sub
        extra = [submass_element(sub, np.tile([-1.0, 0.0, 1.0], (B, 1)), B, _b(share, B))]
    if np.any(M[:, 1, 1] <= 0) or not np.all(np.isfinite(M)):
        raise InputError("unsprung mass is not positive", field="unsprung_mass", expected="> 0 kg")
    if np.any(M[:, 0, 0] <= 0):
        raise InputError("sprung mass share is not positive", field="sprung_mass", expected="> 0 kg")
    row = np.zeros((B, nq))
    row[:, 0] = 1.0
    Grow = -row.copy()
    Grow[:, 1] = 1.0
    el = _element(name, c, frame, Grow, B)
    ty = _tyre(name, c, 1, 0, 1.0, load, B)
    st = Station(name, 1, row, [0], [0], _b(c.unsprung_mass, B), 0, "")
    coords = ("body", "unsprung") + (("submass",) if sub is not None else ())
    return RideModel("quarter", coords, M, [el, *extra], [ty], [st], ("post",), batch)


__all__ = ["corner_element", "full_car", "half_car", "quarter_car", "quarter_car_model", "submass_element"]
