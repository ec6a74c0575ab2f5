"""Aerodynamic models: drag and downforce per axle, eq. (6.11)-(6.12), chosen from :data:`AEROS`.

``constant``
    Constant coefficients: ``cd_a`` and either ``cl_a`` + ``balance`` or
    ``cl_a_front`` + ``cl_a_rear`` (all [m^2], downforce positive).
``ride_height_map``
    C_L, C_D and aero balance as functions of front and rear ride height (fig. 6-8):
    a quadratic polynomial about reference heights, or a regular table (CSV) interpolated
    bilinearly or by a cubic spline (``interpolation: spline``).  Inputs outside the table are
    clamped to its edge.

All methods accept floats, numpy arrays or casadi symbols.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inerter.config import ConfigNode
from inerter.config.limits import BALANCE_RANGE, MAX_RIDE_HEIGHT
from inerter.config.limits import MAX_AERO_AREA as MAX_AREA
from inerter.errors import InputError
from inerter.model.vehicle.registry import Registry
from inerter.model.vehicle.tables import Table2

#: aero model registry: name -> class
AEROS: Registry = Registry("aero", default="constant")

RHO_AIR = 1.225  # [kg/m^3] ISA sea level, the default air density


class Aero:
    """Interface: coefficient areas and forces as functions of ride heights."""

    name = "?"
    rho: float = RHO_AIR
    #: True if the coefficients change with ride height (the QSS solver then iterates ride heights)
    depends_on_ride_height = False

    def areas(self, h_front, h_rear):
        """Coefficient areas (CL A front, CL A rear, CD A) [m^2] at ride heights [m]."""
        raise NotImplementedError

    def forces(self, v, h_front=0.0, h_rear=0.0):
        """Downforce front, downforce rear and drag [N] at speed ``v`` [m/s], eq. (6.11)-(6.12)."""
        q = 0.5 * self.rho * v * v
        clf, clr, cd = self.areas(h_front, h_rear)
        return q * clf, q * clr, q * cd  # eq. (6.12), (6.12), (6.11)

    def coefficients(self, h_front, h_rear):
        """(C_L A total, balance front fraction, C_D A) at ride heights (for histories)."""
        clf, clr, cd = self.areas(h_front, h_rear)
        cl = clf + clr
        return cl, clf / cl, cd


@AEROS.register("constant")
class ConstantAero(Aero):
    """Constant drag and downforce areas."""

    def __init__(self, cd_a: float, cl_a_front: float, cl_a_rear: float, rho: float = RHO_AIR) -> None:
        self.cd_a, self.cl_a_front, self.cl_a_rear, self.rho = (
            float(cd_a),
            float(cl_a_front),
            float(cl_a_rear),
            float(rho),
        )

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> ConstantAero:
        rho = node.quantity("rho", "kg/m^3", RHO_AIR, min=0.5, max=2.0)
        cd_a = node.quantity("cd_a", "m^2", min=0.0, max=MAX_AREA)
        if "cl_a_front" in node or "cl_a_rear" in node:
            if "cl_a" in node or "balance" in node:
                raise node.error("cl_a", "give either cl_a + balance or cl_a_front + cl_a_rear, not both")
            clf = node.quantity("cl_a_front", "m^2", min=-MAX_AREA, max=MAX_AREA)
            clr = node.quantity("cl_a_rear", "m^2", min=-MAX_AREA, max=MAX_AREA)
        else:
            cl = node.quantity("cl_a", "m^2", min=-MAX_AREA, max=MAX_AREA)
            bal = node.quantity("balance", "1", min=0.0, max=1.0)
            clf, clr = cl * bal, cl * (1.0 - bal)
        return cls(cd_a, clf, clr, rho)

    def areas(self, h_front, h_rear):
        z = 0.0 * h_front + 0.0 * h_rear
        return self.cl_a_front + z, self.cl_a_rear + z, self.cd_a + z


class _Poly2:
    """c0 + c1 dhf + c2 dhr + c3 dhf^2 + c4 dhf dhr + c5 dhr^2 about (hf_ref, hr_ref)."""

    def __init__(self, c, hf_ref, hr_ref):
        self.c, self.hf_ref, self.hr_ref = [float(x) for x in c], hf_ref, hr_ref

    def __call__(self, hf, hr):
        a, b = hf - self.hf_ref, hr - self.hr_ref
        c = self.c
        return c[0] + c[1] * a + c[2] * b + c[3] * a * a + c[4] * a * b + c[5] * b * b


def read_aero_table(path: Path, field: str):
    """Read a CSV aero map with header ``h_front,h_rear,cl,cd,balance`` (heights in m) on a full grid.

    Returns
    -------
    hf, hr : ndarray
        Sorted unique grid heights [m].
    cl, cd, balance : ndarray (len(hf), len(hr))
    """
    try:
        raw = np.genfromtxt(path, delimiter=",", names=True, comments="#")
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read aero table: {exc}", file=path, field=field) from None
    need = ("h_front", "h_rear", "cl", "cd", "balance")
    names = raw.dtype.names or ()
    if any(n not in names for n in need):
        raise InputError(
            f"columns {list(names)}", file=path, field=field, expected="columns " + ",".join(need)
        )
    if any(not np.all(np.isfinite(raw[n])) for n in need):
        raise InputError("non-finite value", file=path, field=field, expected="finite numbers")
    hf, hr = np.unique(raw["h_front"]), np.unique(raw["h_rear"])
    if len(hf) < 2 or len(hr) < 2 or len(raw) != len(hf) * len(hr):
        raise InputError(
            f"{len(raw)} rows for {len(hf)} x {len(hr)} heights",
            file=path,
            field=field,
            expected="a full regular grid of at least 2 x 2 heights",
        )
    out = []
    for n in ("cl", "cd", "balance"):
        grid = np.full((len(hf), len(hr)), np.nan)
        grid[np.searchsorted(hf, raw["h_front"]), np.searchsorted(hr, raw["h_rear"])] = raw[n]
        if np.isnan(grid).any():
            raise InputError(
                "duplicate grid points", file=path, field=field, expected="each (h_front, h_rear) once"
            )
        out.append(grid)
    return hf, hr, *out


@AEROS.register("ride_height_map")
class RideHeightMapAero(Aero):
    """C_L, C_D and balance as smooth functions or tables of (h_front, h_rear) (fig. 6-8).

    Parameters
    ----------
    area : float
        Reference (frontal) area A [m^2].
    cl, cd, balance : callable
        ``f(h_front, h_rear)`` -> coefficient [-] (balance = front share of downforce).
    """

    depends_on_ride_height = True

    def __init__(self, area: float, cl, cd, balance, rho: float = RHO_AIR) -> None:
        self.area, self.cl, self.cd, self.balance, self.rho = float(area), cl, cd, balance, float(rho)

    @classmethod
    def from_config(cls, node: ConfigNode, *, base_dir: Path | None = None, **_) -> RideHeightMapAero:
        rho = node.quantity("rho", "kg/m^3", RHO_AIR, min=0.5, max=2.0)
        area = node.quantity("area", "m^2", min=0.0, strict_min=True, max=MAX_AREA)
        if "table" in node:
            rel = node.string("table")
            p = Path(rel) if Path(rel).is_absolute() else (base_dir or Path(".")) / rel
            if not p.exists():
                raise node.error("table", f"file not found: {p}", expected="a CSV aero map")
            method = node.string("interpolation", "bilinear", choices=Table2.METHODS)
            hf, hr, cl, cd, bal = read_aero_table(p, node.key("table"))
            try:
                maps = [Table2(hf, hr, v, n, method) for v, n in ((cl, "cl"), (cd, "cd"), (bal, "balance"))]
            except ValueError as exc:
                raise node.error("interpolation", str(exc)) from None
            return cls(area, *maps, rho)
        poly = node.sub("polynomial")
        hf_ref = poly.quantity("h_front_ref", "m", min=0.0, max=MAX_RIDE_HEIGHT)
        hr_ref = poly.quantity("h_rear_ref", "m", min=0.0, max=MAX_RIDE_HEIGHT)
        fns = [_Poly2(poly.quantities(k, "1", length=6), hf_ref, hr_ref) for k in ("cl", "cd", "balance")]
        poly.done()
        return cls(area, *fns, rho=rho)

    def areas(self, h_front, h_rear):
        cl = self.cl(h_front, h_rear) * self.area
        bal = self.balance(h_front, h_rear)
        return cl * bal, cl * (1.0 - bal), self.cd(h_front, h_rear) * self.area


def check_ride_height_map(aero, h_front: float, h_rear: float, node, n: int = 21) -> None:
    """Refuse a ride-height aero map that gives non-finite, negative-drag or oversized forces
    (``|C_L| A`` or ``C_D A`` above :data:`MAX_AREA`) or a balance outside
    :data:`~inerter.config.limits.BALANCE_RANGE` anywhere between the ground and twice the
    static ride heights ``h_front``, ``h_rear`` [m], where the lap takes the car (the map is
    extrapolated beyond its points there).  ``node`` is the car's ``aero`` config node: the
    :class:`~inerter.errors.InputError` names it."""
    hf, hr = np.meshgrid(np.linspace(0.0, 2.0 * h_front, n), np.linspace(0.0, 2.0 * h_rear, n))
    field = "table" if "table" in node else "polynomial"
    lo, hi = BALANCE_RANGE
    with np.errstate(all="ignore"):
        cl, cd, bal = (np.asarray(f(hf, hr), float) * k for f, k in
                       ((aero.cl, aero.area), (aero.cd, aero.area), (aero.balance, 1.0)))
    for name, val, ok, expected in (
            ("cl", cl, np.isfinite(cl) & (np.abs(cl) <= MAX_AREA), f"|C_L| x area <= {MAX_AREA:g} m^2"),
            ("cd", cd, np.isfinite(cd) & (cd >= 0.0) & (cd <= MAX_AREA),
             f"0 <= C_D x area <= {MAX_AREA:g} m^2"),
            ("balance", bal, np.isfinite(bal) & (bal >= lo) & (bal <= hi) & (np.abs(cl * bal) <= MAX_AREA)
             & (np.abs(cl * (1.0 - bal)) <= MAX_AREA),
             f"a balance of {lo:g} to {hi:g} and each axle's |C_L| x area <= {MAX_AREA:g} m^2")):
        if not np.all(ok):
            i = np.unravel_index(np.argmin(ok), ok.shape)
            raise node.error(
                field if field == "table" else f"{field}.{name}",
                f"the map gives {name} {'x area ' if name != 'balance' else ''}{val[i]:g} at ride heights "
                f"{hf[i]:.3f} / {hr[i]:.3f} m (front / rear)",
                expected=f"{expected} between the ground and twice the static ride heights")
