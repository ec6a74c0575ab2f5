"""Road-spectrum objectives: exact RMS responses to a random road at speed V.

The front wheel sees a road of displacement PSD ``G(f)`` [m^2/Hz]; the rear
wheel sees the same road delayed by ``tau = wb / V``.  For a response with
FRFs ``H_F`` (front input) and ``H_R`` (rear input) the variance is

    sigma^2 = integral |H_F(f) + H_R(f) exp(-j 2 pi f tau)|^2 G(f) df

over the analysis band (trapezoid rule on the frequency grid): the front and
rear inputs are fully correlated, no heuristic modal weighting.  Road PSDs are
submodels chosen by name from :data:`ROADS`.
"""

from __future__ import annotations

import numpy as np

from inerter.config import ConfigNode
from inerter.track.road import ISO_8608_CLASSES, ISO_8608_REFERENCE, ISO_8608_WAVINESS, psd_temporal

ROADS: dict[str, type[RoadSpectrum]] = {}

#: ISO 8608 class -> geometric-mean G_d(n0) [m^3] at n0 = 0.1 cycle/m (the track module's table)
ISO8608_CLASSES = ISO_8608_CLASSES


def register(name: str):
    def deco(cls):
        ROADS[name] = cls
        cls.name = name
        return cls

    return deco


class RoadSpectrum:
    """Interface: ``psd(f, speed) -> G(f)`` temporal displacement PSD [m^2/Hz]."""

    name = "base"

    def psd(self, f, speed: float) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def describe(self) -> dict:
        return {"kind": self.name, **self.__dict__}


@register("iso8608")
class Iso8608(RoadSpectrum):
    """ISO 8608: ``G_d(n) = G_d(n0) (n / n0)^-w``, n0 = 0.1 cycle/m; temporal ``G(f) = G_d(f/V) / V``.

    Config: ``class: A..H`` (geometric mean) or ``gd0: <m^3>``, ``waviness: 2``.
    """

    def __init__(self, node: ConfigNode) -> None:
        cls = node.string("class", None, choices=list(ISO8608_CLASSES))
        self.gd0 = node.quantity(
            "gd0", "m^3", None if cls is None else ISO8608_CLASSES[cls], min=0, strict_min=True
        )
        if self.gd0 is None:
            raise node.error("class", "missing: give class or gd0", expected="class A..H or gd0")
        self.waviness = node.quantity("waviness", "1", ISO_8608_WAVINESS, min=0.5, max=4.0)

    def psd(self, f, speed):
        # eq. (4.10)-(4.11) with the ISO reference 0.1 cycle/m
        return psd_temporal(f, self.gd0, self.waviness, speed, omega_ref=ISO_8608_REFERENCE)


@register("power_law")
class PowerLaw(RoadSpectrum):
    """Eq. (4.10): ``G_f = G_f0 f^-n``, temporal, fitted at the speed of interest (eq. 4.11 folded in).

    Config: ``gf0`` [m^2 Hz^(n-1)] and ``n``.
    """

    def __init__(self, node: ConfigNode) -> None:
        self.gf0 = node.quantity("gf0", "1", min=0, strict_min=True)
        self.n = node.quantity("n", "1", min=0.0, max=5.0)

    def psd(self, f, speed):
        return self.gf0 * np.asarray(f, float) ** (-self.n)


def make_road(node: ConfigNode) -> RoadSpectrum:
    """A road spectrum from a config mapping with ``kind`` (default iso8608)."""
    kind = node.string("kind", "iso8608", choices=list(ROADS))
    road = ROADS[kind](node)
    node.done()
    return road


def correlated_rms(h_front, h_rear, f, psd, tau: float) -> np.ndarray:
    """RMS response to a wheelbase-delayed random road [response unit].

    Parameters
    ----------
    h_front, h_rear : complex arrays (..., n_f)
        FRFs per unit front / rear road displacement.
    f : array (n_f,)
        Frequency grid [Hz].
    psd : array (n_f,)
        Road displacement PSD [m^2/Hz].
    tau : float
        Delay wb / V [s].
    """
    h = np.asarray(h_front) + np.asarray(h_rear) * np.exp(-2j * np.pi * np.asarray(f) * tau)
    return np.sqrt(np.trapezoid(np.abs(h) ** 2 * psd, f, axis=-1))


def spectrum_objectives(
    frf: dict,
    f,
    psd,
    *,
    speed: float,
    a: float,
    b: float,
    w_front: float,
    w_rear: float,
    q_front: float = 0.5,
    q_rear: float = 0.5,
) -> np.ndarray:
    """S1, S2, S3: road-spectrum counterparts of J1-J3.

    S1 = q_f sigma(dF_F) + q_r sigma(dF_R) [N]; S2 = q_f sigma(RH_F) + q_r sigma(RH_R) [m];
    S3 = sigma(E_CoG) [m] with the linearised CoG shift of eq. (7.14).
    """
    from inerter.objectives.criteria import cog_shift

    wb = a + b
    tau = wb / speed
    rms = lambda k: correlated_rms(*frf[k], f, psd, tau)  # noqa: E731
    s1 = q_front * rms("cpl_front") + q_rear * rms("cpl_rear")
    s2 = q_front * rms("rh_front") + q_rear * rms("rh_rear")
    ef = cog_shift(frf["cpl_front"][0], frf["cpl_rear"][0], w_front, w_rear, wb)
    er = cog_shift(frf["cpl_front"][1], frf["cpl_rear"][1], w_front, w_rear, wb)
    s3 = correlated_rms(ef, er, f, psd, tau)
    return np.stack(np.broadcast_arrays(s1, s2, s3), axis=-1)
