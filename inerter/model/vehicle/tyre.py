"""Horizontal (handling) tyre models for the lap-time simulation.

Two models behind one interface, chosen by name from :data:`TYRES`:

``pacejka``
    Magic Formula with combined slip (thesis eq. 6.7-6.8, Pacejka 2006 ch. 4, MF 5.2
    naming of the coefficients) and load-dependent relaxation lengths (eq. 6.9).
``friction_ellipse``
    The force-potential tyre of the TUM laptime-simulation: mu = mu0 + dmu/dFz (Fz - Fz0),
    separately in x and y, combined with an exponent-n ellipse; plus a normalised-slip
    magic-formula curve so it can also be driven by slips.

Every method accepts floats, numpy arrays or casadi symbols (see :mod:`.ops`).
Sign convention: slip ratio kappa > 0 drives, slip angle alpha > 0 gives Fy > 0.
"""

from __future__ import annotations

import math

import numpy as np

from inerter.config import ConfigNode
from inerter.config.limits import MAX_TYRE_RADIUS
from inerter.model.vehicle import ops
from inerter.model.vehicle.registry import Registry

#: tyre model registry: name -> class
TYRES: Registry = Registry("tyre")


def magic_formula(x, B, C, D, E):
    """The Magic Formula y = D sin[C atan{Bx - E(Bx - atan(Bx))}], eq. (6.7).

    Parameters
    ----------
    x : array_like
        Slip (slip ratio [-] or slip angle [rad]), already shifted by S_H.
    B, C, D, E : array_like
        Stiffness [1/x], shape [-], peak [N] and curvature [-] factors.

    Returns
    -------
    y : array_like
        Force [N] (add S_V for the output).
    """
    bx = B * x
    return D * ops.sin(C * ops.atan(bx - E * (bx - ops.atan(bx))))  # eq. (6.7)


def cos_atan(z):
    """``cos(atan(z)) = 1 / sqrt(1 + z^2)`` [-], the combined-slip factors of eq. (6.8).

    The same function as the composition (exact for real ``z``) for a square root and a
    division instead of two transcendental calls: the lap's RK4 step evaluates it four times
    per stage (docs/lts.md session 24).
    """
    return 1.0 / ops.sqrt(1.0 + z * z)


def sin_2atan(x):
    """``sin(2 atan(x)) = 2 x / (1 + x^2)`` [-], the load curve of eq. (6.9) (exact for real ``x``)."""
    return 2.0 * x / (1.0 + x * x)


class LapTyre:
    """Interface of a handling tyre model (one tyre; axles hold one instance each)."""

    name = "?"
    #: exponent n of the friction envelope (Fx/Fxmax)^n + (Fy/Fymax)^n <= 1 used by QSS
    ellipse_exponent: float = 2.0
    #: unloaded radius [m]
    radius: float = 0.33
    #: relative growth of the rolling radius per m/s above ``radius_ref_speed`` [s/m]
    radius_growth: float = 0.0
    #: speed at which the rolling radius equals ``radius`` [m/s]
    radius_ref_speed: float = 0.0

    def rolling_radius(self, v):
        """Rolling radius [m] at road speed ``v`` [m/s]: r0 (1 + growth (v - v_ref))."""
        return self.radius * (1.0 + self.radius_growth * (v - self.radius_ref_speed))

    def _read_growth(self, node: ConfigNode) -> LapTyre:
        self.radius_growth = node.quantity("radius_growth", "s/m", 0.0, min=0.0)
        self.radius_ref_speed = node.quantity("radius_growth_ref_speed", "m/s", 0.0, min=0.0)
        return self

    def mu(self, fz):
        """Peak friction coefficients (mu_x, mu_y) [-] at load ``fz`` [N]."""
        raise NotImplementedError

    def peak_forces(self, fz):
        """Pure-slip force potentials (Fx_max, Fy_max) [N] at load ``fz`` [N]."""
        mx, my = self.mu(fz)
        return mx * fz, my * fz

    def forces(self, slip_ratio, slip_angle, fz):
        """Steady-state combined-slip forces (Fx, Fy) [N].

        Parameters
        ----------
        slip_ratio : array_like
            Longitudinal slip kappa [-].
        slip_angle : array_like
            Slip angle alpha [rad].
        fz : array_like
            Vertical load [N] (> 0).
        """
        raise NotImplementedError

    def relaxation_lengths(self, fz):
        """Load-dependent relaxation lengths (sigma_kappa, sigma_alpha) [m] for eq. (6.9)."""
        raise NotImplementedError

    def fx_remaining(self, fy, fz):
        """Longitudinal force still available when ``fy`` [N] is used, on the friction envelope.

        ``Fx_max (1 - |Fy/Fy_max|^n)^(1/n)`` (0 when Fy exceeds the potential).
        """
        fxm, fym = self.peak_forces(fz)
        n = self.ellipse_exponent
        util = ops.fmin(ops.fabs(fy) / fym, 1.0)
        return fxm * ops.power(ops.fmax(1.0 - ops.power(util, n), 0.0), 1.0 / n)

    def usage(self, fx, fy, fz):
        """Friction usage (|Fx|/Fx_max)^n + (|Fy|/Fy_max)^n [-]; <= 1 is feasible."""
        fxm, fym = self.peak_forces(fz)
        n = self.ellipse_exponent
        return ops.power(ops.fabs(fx) / fxm, n) + ops.power(ops.fabs(fy) / fym, n)

    def to_dict(self) -> dict:
        """Plain-data description (for artefacts)."""
        return {"model": self.name, **{k: v for k, v in vars(self).items() if isinstance(v, (int, float))}}


def transient_slip_rate(slip_transient, slip_steady, vx, sigma):
    """Rate of the transient slip of a first-order relaxation model, eq. (6.9).

    ``sigma dx'/dt + |Vx| x' = |Vx| x``, i.e. ``dx'/dt = |Vx| (x - x') / sigma``.

    Parameters
    ----------
    slip_transient : array_like
        Current transient (lagged) slip x' [-] or [rad].
    slip_steady : array_like
        Steady-state slip x from the kinematics.
    vx : array_like
        Forward speed of the wheel centre [m/s].
    sigma : array_like
        Relaxation length [m] (from :meth:`LapTyre.relaxation_lengths`).

    Returns
    -------
    rate : array_like
        dx'/dt [1/s].
    """
    return ops.fabs(vx) * (slip_steady - slip_transient) / sigma  # eq. (6.9)


#: the range [lo, hi] (and whether lo itself is excluded) a config's Magic Formula coefficient
#: must lie in: wide bounds around published MF 5.2 tyres (Pacejka 2006, ch. 4 and appendix 3;
#: TIR files of passenger and racing tyres), so a value outside is a typo, not a tyre.  This
#: model's sign convention takes the magnitudes of pKy1 (a TIR file's is negative) and of the
#: relaxation coefficients pTy1, pTy2.
MF_RANGES = {
    "pCx1": (1.0, 2.5, False), "pCy1": (1.0, 2.5, False),        # shape: a peak needs C > 1
    "pDx1": (0.0, 4.0, True), "pDy1": (0.0, 4.0, True),          # peak friction
    "pDx2": (-1.0, 1.0, False), "pDy2": (-1.0, 1.0, False),      # its load sensitivity
    "pKx1": (0.0, 200.0, True), "pKx2": (-20.0, 20.0, False), "pKx3": (-5.0, 5.0, False),
    "pKy1": (0.0, 500.0, True), "pKy2": (0.0, 20.0, True),
    "pEx1": (-20.0, 1.0, False), "pEx2": (-20.0, 20.0, False),   # curvature (E <= 1)
    "pEy1": (-20.0, 1.0, False), "pEy2": (-20.0, 20.0, False),
    "pHx1": (-0.5, 0.5, False), "pVx1": (-0.5, 0.5, False),      # shifts
    "pHy1": (-0.5, 0.5, False), "pVy1": (-0.5, 0.5, False),
    "rBx1": (0.0, 200.0, False), "rBx2": (-200.0, 200.0, False), "rCx1": (0.0, 3.0, True),
    "rBy1": (0.0, 200.0, False), "rBy2": (-200.0, 200.0, False), "rCy1": (0.0, 3.0, True),
    "rVy1": (-2.0, 2.0, False), "rVy4": (-200.0, 200.0, False), "rVy5": (-10.0, 10.0, False),
    "rVy6": (-200.0, 200.0, False),
    "pTx1": (0.0, 50.0, True), "pTx2": (-50.0, 50.0, False), "pTx3": (-20.0, 20.0, False),
    "pTy1": (0.0, 50.0, True), "pTy2": (0.0, 50.0, True),
}


def _coef_range(name: str) -> dict:
    lo, hi, strict = MF_RANGES[name]
    return {"min": lo, "max": hi, "strict_min": strict}


@TYRES.register("pacejka")
class PacejkaTyre(LapTyre):
    """Magic Formula tyre with combined slip (eq. 6.7-6.8) and relaxation (eq. 6.9).

    Coefficients follow the MF 5.2 names of Pacejka (2006), zero camber, scaling factors 1.
    ``dfz = (Fz - Fz0)/Fz0``.  Pure slip: ``D = (pD1 + pD2 dfz) Fz``; ``Kx = Fz (pKx1 + pKx2 dfz)
    exp(pKx3 dfz)``; ``Ky = pKy1 Fz0 sin(2 atan(Fz/(pKy2 Fz0)))``; ``E = pE1 + pE2 dfz``.
    Combined (eq. 6.8): ``Fx = Gxa Fx0``, ``Gxa = cos(rCx1 atan(rBx1 cos(atan(rBx2 kappa)) alpha))``;
    ``Fy = Gyk Fy0 + SVyk``, ``Gyk = cos(rCy1 atan(rBy1 cos(atan(rBy2 alpha)) kappa))``,
    ``SVyk = mu_y Fz rVy1 cos(atan(rVy4 alpha)) sin(rVy5 atan(rVy6 kappa))``.
    Relaxation: ``sigma_kappa = Fz (pTx1 + pTx2 dfz) exp(-pTx3 dfz) R0/Fz0``,
    ``sigma_alpha = pTy1 sin(2 atan(Fz/(pTy2 Fz0))) R0``.
    """

    _REQUIRED = ("pCx1", "pDx1", "pKx1", "pEx1", "pCy1", "pDy1", "pKy1", "pKy2", "pEy1")
    _OPTIONAL = {
        "pDx2": 0.0,
        "pEx2": 0.0,
        "pKx2": 0.0,
        "pKx3": 0.0,
        "pDy2": 0.0,
        "pEy2": 0.0,
        "pHx1": 0.0,
        "pVx1": 0.0,
        "pHy1": 0.0,
        "pVy1": 0.0,
        "rBx1": 10.0,
        "rBx2": 10.0,
        "rCx1": 1.0,
        "rBy1": 10.0,
        "rBy2": 10.0,
        "rCy1": 1.0,
        "rVy1": 0.0,
        "rVy4": 0.0,
        "rVy5": 0.0,
        "rVy6": 0.0,
        "pTx1": 1.0,
        "pTx2": 0.0,
        "pTx3": 0.0,
        "pTy1": 2.0,
        "pTy2": 2.0,
    }

    def __init__(self, fz0: float, radius: float, ellipse_exponent: float = 2.0, **coef: float) -> None:
        self.fz0 = float(fz0)
        self.radius = float(radius)
        self.ellipse_exponent = float(ellipse_exponent)
        missing = [k for k in self._REQUIRED if k not in coef]
        if missing:
            raise TypeError(f"missing Magic Formula coefficients: {missing}")
        for k, v in {**self._OPTIONAL, **coef}.items():
            setattr(self, k, float(v))

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> PacejkaTyre:
        kw = {
            "fz0": node.quantity("fz0", "N", min=1.0),
            "radius": node.quantity("radius", "m", min=0.05, max=MAX_TYRE_RADIUS),
            "ellipse_exponent": node.quantity("ellipse_exponent", "1", 2.0, min=1.0, max=4.0),
        }
        for k in cls._REQUIRED:
            kw[k] = node.quantity(k, "1", **_coef_range(k))
        for k, d in cls._OPTIONAL.items():
            kw[k] = node.quantity(k, "1", d, **_coef_range(k))
        return cls(**kw)._read_growth(node)

    def _dfz(self, fz):
        return (fz - self.fz0) / self.fz0

    def mu(self, fz):
        d = self._dfz(fz)
        return self.pDx1 + self.pDx2 * d, self.pDy1 + self.pDy2 * d

    def pure_fx(self, slip_ratio, fz):
        """Pure longitudinal force Fx0 [N], eq. (6.7) with x = kappa + S_Hx."""
        d = self._dfz(fz)
        mux, _ = self.mu(fz)
        D = mux * fz
        # B = K / (C D) with the load factored out of K and D (K = fz k, D = mu fz): the same
        # value for fz > 0, and finite at fz = 0 (a lifted wheel: D = 0, no force)
        k_per_fz = (self.pKx1 + self.pKx2 * d) * ops.exp(self.pKx3 * d)
        B = k_per_fz / (self.pCx1 * mux)
        E = ops.fmin(self.pEx1 + self.pEx2 * d, 1.0)
        return magic_formula(slip_ratio + self.pHx1, B, self.pCx1, D, E) + self.pVx1 * fz

    def pure_fy(self, slip_angle, fz):
        """Pure lateral force Fy0 [N], eq. (6.7) with x = alpha + S_Hy."""
        d = self._dfz(fz)
        _, muy = self.mu(fz)
        D = muy * fz
        # K = pKy1 fz0 sin(2 atan(x)) = pKy1 fz0 2 x / (1 + x^2), x = fz / (pKy2 fz0): K / fz in
        # closed form, so B = K / (C D) is finite at fz = 0 (same value for fz > 0)
        x = fz / (self.pKy2 * self.fz0)
        k_per_fz = 2.0 * self.pKy1 / (self.pKy2 * (1.0 + x * x))
        B = k_per_fz / (self.pCy1 * muy)
        E = ops.fmin(self.pEy1 + self.pEy2 * d, 1.0)
        return magic_formula(slip_angle + self.pHy1, B, self.pCy1, D, E) + self.pVy1 * fz

    def forces(self, slip_ratio, slip_angle, fz):
        fx0 = self.pure_fx(slip_ratio, fz)
        fy0 = self.pure_fy(slip_angle, fz)
        bxa = self.rBx1 * cos_atan(self.rBx2 * slip_ratio)
        gxa = ops.cos(self.rCx1 * ops.atan(bxa * slip_angle))  # weighting G_xa
        byk = self.rBy1 * cos_atan(self.rBy2 * slip_angle)
        gyk = ops.cos(self.rCy1 * ops.atan(byk * slip_ratio))  # weighting G_yk
        _, muy = self.mu(fz)
        svyk = (
            muy
            * fz
            * self.rVy1
            * cos_atan(self.rVy4 * slip_angle)
            * ops.sin(self.rVy5 * ops.atan(self.rVy6 * slip_ratio))
        )
        return gxa * fx0, gyk * fy0 + svyk  # eq. (6.8)

    def relaxation_lengths(self, fz):
        d = self._dfz(fz)
        sk = fz * (self.pTx1 + self.pTx2 * d) * ops.exp(-self.pTx3 * d) * self.radius / self.fz0
        sa = self.pTy1 * sin_2atan(fz / (self.pTy2 * self.fz0)) * self.radius  # eq. (6.9)
        return sk, sa


@TYRES.register("friction_ellipse")
class FrictionEllipseTyre(LapTyre):
    """Load-sensitive friction-ellipse tyre (TUM laptime-simulation model).

    ``mu_i = mu0_i + dmu_i/dFz (Fz - Fz0)`` for i = x, y; envelope
    ``(|Fx|/Fx_max)^n + (|Fy|/Fy_max)^n <= 1``.  For slip-driven use, a normalised-slip curve
    ``F/F_max = sin(C atan(B s))`` with ``B = tan(pi/(2C))`` peaks at ``s = 1``, where
    ``s = ||(kappa/kappa_peak, tan(alpha)/alpha_peak)||_n``, so the slip-driven forces lie
    exactly on the same envelope at the peak.  Relaxation lengths are constants.
    """

    def __init__(
        self,
        fz0: float,
        mu_x: float,
        mu_y: float,
        dmu_x_dfz: float = 0.0,
        dmu_y_dfz: float = 0.0,
        ellipse_exponent: float = 2.0,
        radius: float = 0.33,
        slip_ratio_peak: float = 0.1,
        slip_angle_peak: float = math.radians(6.0),
        shape: float = 1.6,
        sigma_kappa: float = 0.1,
        sigma_alpha: float = 0.3,
    ) -> None:
        self.fz0, self.mu_x, self.mu_y = float(fz0), float(mu_x), float(mu_y)
        self.dmu_x_dfz, self.dmu_y_dfz = float(dmu_x_dfz), float(dmu_y_dfz)
        self.ellipse_exponent, self.radius = float(ellipse_exponent), float(radius)
        self.slip_ratio_peak, self.slip_angle_peak = float(slip_ratio_peak), float(slip_angle_peak)
        self.shape = float(shape)
        self.sigma_kappa, self.sigma_alpha = float(sigma_kappa), float(sigma_alpha)

    @classmethod
    def from_config(cls, node: ConfigNode, **_) -> FrictionEllipseTyre:
        return cls(
            fz0=node.quantity("fz0", "N", min=1.0),
            mu_x=node.quantity("mu_x", "1", min=0.0, strict_min=True),
            mu_y=node.quantity("mu_y", "1", min=0.0, strict_min=True),
            dmu_x_dfz=node.quantity("dmu_x_dfz", "1/N", 0.0, max=0.0),
            dmu_y_dfz=node.quantity("dmu_y_dfz", "1/N", 0.0, max=0.0),
            ellipse_exponent=node.quantity("ellipse_exponent", "1", 2.0, min=1.0, max=4.0),
            radius=node.quantity("radius", "m", 0.33, min=0.05, max=MAX_TYRE_RADIUS),
            slip_ratio_peak=node.quantity("slip_ratio_peak", "1", 0.1, min=1e-3),
            slip_angle_peak=node.quantity("slip_angle_peak", "rad", math.radians(6.0), min=1e-3),
            shape=node.quantity("shape", "1", 1.6, min=1.01, max=1.99),
            sigma_kappa=node.quantity("sigma_kappa", "m", 0.1, min=1e-3),
            sigma_alpha=node.quantity("sigma_alpha", "m", 0.3, min=1e-3),
        )._read_growth(node)

    def mu(self, fz):
        d = fz - self.fz0
        return self.mu_x + self.dmu_x_dfz * d, self.mu_y + self.dmu_y_dfz * d

    def forces(self, slip_ratio, slip_angle, fz):
        n = self.ellipse_exponent
        fxm, fym = self.peak_forces(fz)
        sx = slip_ratio / self.slip_ratio_peak
        sy = ops.tan(slip_angle) / self.slip_angle_peak
        eps = 1e-9
        s = ops.power(ops.power(ops.smooth_abs(sx, eps), n) + ops.power(ops.smooth_abs(sy, eps), n), 1.0 / n)
        C = self.shape
        B = math.tan(math.pi / (2.0 * C))
        f = ops.sin(C * ops.atan(B * s)) / s  # normalised curve divided by s
        return fxm * f * sx, fym * f * sy

    def relaxation_lengths(self, fz):
        return self.sigma_kappa + 0.0 * fz, self.sigma_alpha + 0.0 * fz


def peak_slip_angle(tyre: LapTyre, fz, alpha_max: float = 0.6, n: int = 1201):
    """Slip angle of the peak pure lateral force of ``tyre`` at wheel loads ``fz``.

    The pure-slip curve ``Fy(alpha)`` (slip ratio 0) is evaluated on ``n`` points of
    ``[0, alpha_max]`` and of ``[-alpha_max, 0]``; the peak of each side is refined by the
    parabola through its three nearest points, and the larger of the two (a tyre with a shift
    S_Hy peaks later on one side) is returned.  Works for any :class:`LapTyre`.

    Parameters
    ----------
    tyre : LapTyre
        Handling tyre (one wheel).
    fz : array_like
        Vertical loads of one wheel [N].
    alpha_max : float
        Search range [rad].
    n : int
        Grid points per side.

    Returns
    -------
    alpha_peak : ndarray
        Slip angle magnitude of the peak [rad], shape of ``fz``; NaN where the force still rises
        at ``alpha_max`` (no peak within the range).
    """
    fz = np.asarray(fz, float)
    a = np.linspace(0.0, float(alpha_max), int(n))
    loads = np.atleast_1d(fz).ravel()[None, :]
    peaks = []
    for sign in (1.0, -1.0):
        fy = sign * np.asarray(tyre.forces(0.0 * a[:, None], sign * a[:, None], loads)[1], float)
        fy = np.broadcast_to(fy, (len(a), loads.shape[1]))
        i = np.argmax(fy, axis=0)
        inner = (i > 0) & (i < len(a) - 1)
        j = np.clip(i, 1, len(a) - 2)
        cols = np.arange(loads.shape[1])
        y0, y1, y2 = fy[j - 1, cols], fy[j, cols], fy[j + 1, cols]
        curv = y0 - 2.0 * y1 + y2
        shift = np.where(curv < 0.0, 0.5 * (y0 - y2) / np.where(curv < 0.0, curv, -1.0), 0.0)
        peaks.append(np.where(inner, a[j] + np.clip(shift, -0.5, 0.5) * (a[1] - a[0]), np.nan))
    out = np.fmax(peaks[0], peaks[1])
    out = np.where(np.isnan(peaks[0]) | np.isnan(peaks[1]), np.nan, out)
    return out.reshape(fz.shape)
