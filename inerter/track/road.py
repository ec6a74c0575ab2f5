"""Vertical road profiles: power-law PSDs (eq. 4.8-4.11, ISO 8608 classes), synthesis, wheel inputs.

The road elevation is a random signal whose one-sided spatial PSD follows a
power law (eq. 4.8, Verros et al. 2005)::

    G(Omega) = G0 * (Omega / Omega_ref)**(-n)        [m^3 = m^2 / (cycle/m)]

with the spatial frequency ``Omega`` [cycle/m], the roughness ``G0`` (the PSD
at ``Omega_ref``; eq. 4.8 has ``Omega_ref = 1 cycle/m``) and the waviness
``n``.  ISO 8608 classes A-H are the case ``Omega_ref = 0.1 cycle/m``,
``n = 2``, ``G0 = 16e-6 * 4**k m^3`` (k = 0 for A ... 7 for H, the geometric
mean of each class).  At a constant speed ``V`` the temporal PSD is
``G_f = G_f0 * f**(-n)`` with ``G_f0 = G0' * V**(n - 1)`` (eq. 4.10-4.11,
``G0'`` the PSD at 1 cycle/m).

A profile is synthesised as a sum of cosines on the FFT grid of the profile's
length, each with the amplitude ``sqrt(2 G(Omega_k) dOmega)`` and a random
phase (ISO 8608 Annex F); the profile is periodic over its length, so on a
closed circuit it joins up at the start line, and its variance equals
``sum_k G(Omega_k) dOmega`` exactly.  Each profile line ("left", "right" or
"centre") draws its phases from its own stream of one seed.  A rear wheel runs
on the profile of the front wheel on its side, delayed by the wheelbase (the
thesis's assumption, section 7.2).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from inerter.config import ConfigNode
from inerter.errors import InputError

#: ISO 8608 road classes: PSD at 0.1 cycle/m [m^3] (geometric mean of the class), waviness 2.
ISO_8608_CLASSES: dict[str, float] = {c: 16e-6 * 4.0**k for k, c in enumerate("ABCDEFGH")}
ISO_8608_REFERENCE = 0.1  # [cycle/m]
ISO_8608_WAVINESS = 2.0

LINES = ("left", "right", "centre")


def psd_spatial(omega, g0, waviness, omega_ref=1.0):
    """One-sided spatial PSD of road elevation, eq. (4.8).

    Parameters
    ----------
    omega : array_like
        Spatial frequency [cycle/m], > 0.
    g0 : float
        PSD at ``omega_ref`` [m^3].
    waviness : float
        Exponent n [-].
    omega_ref : float
        Reference spatial frequency [cycle/m].

    Returns
    -------
    ndarray
        G(Omega) [m^3].
    """
    return g0 * (np.asarray(omega, dtype=float) / omega_ref) ** (-waviness)  # eq. (4.8)


def psd_temporal(f, g0, waviness, speed, omega_ref=1.0):
    """One-sided temporal PSD seen at constant speed, eq. (4.10)-(4.11).

    Parameters
    ----------
    f : array_like
        Frequency [Hz], > 0.
    g0, waviness, omega_ref : float
        As in :func:`psd_spatial`.
    speed : float
        Forward speed V [m/s].

    Returns
    -------
    ndarray
        G_f(f) [m^2/Hz].
    """
    g_unit = g0 * omega_ref**waviness             # PSD coefficient at 1 cycle/m
    g_f0 = g_unit * speed ** (waviness - 1.0)     # eq. (4.11)
    return g_f0 * np.asarray(f, dtype=float) ** (-waviness)  # eq. (4.10)


def iso8608(road_class: str) -> tuple[float, float, float]:
    """``(g0 [m^3], waviness, omega_ref [cycle/m])`` of the ISO 8608 ``road_class`` "A".."H"."""
    key = str(road_class).upper()
    if key not in ISO_8608_CLASSES:
        raise InputError(f"unknown ISO 8608 class {road_class!r}", field="iso_class",
                         expected="one of " + ", ".join(ISO_8608_CLASSES))
    return ISO_8608_CLASSES[key], ISO_8608_WAVINESS, ISO_8608_REFERENCE


def synthesise(length, ds, g0, waviness, rng, omega_ref=1.0, band=(0.01, None)):
    """A periodic random-phase profile with the power-law PSD.

    Parameters
    ----------
    length : float
        Profile length [m] (its period).
    ds : float
        Sample spacing [m].
    g0, waviness, omega_ref : float
        PSD parameters (see :func:`psd_spatial`).
    rng : numpy.random.Generator
        Source of the phases.
    band : (float, float or None)
        Spatial frequencies kept [cycle/m]; None for the upper limit means up
        to (not including) the Nyquist frequency ``1 / (2 ds)``.

    Returns
    -------
    s : ndarray, shape (m,)
        Distances ``k * length / m`` [m].
    z : ndarray, shape (m,)
        Elevation [m], zero mean.
    """
    m = max(4, int(round(length / ds)))
    d_omega = 1.0 / length
    omega = np.arange(m // 2 + 1) * d_omega
    lo, hi = band
    hi = np.inf if hi is None else hi
    keep = (omega >= lo) & (omega <= hi) & (omega > 0)
    if m % 2 == 0:
        keep[-1] = False  # the Nyquist bin has no phase freedom
    amp = np.zeros_like(omega)
    amp[keep] = np.sqrt(2.0 * psd_spatial(omega[keep], g0, waviness, omega_ref) * d_omega)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=omega.shape)
    spec = 0.5 * m * amp * np.exp(1j * phase)
    z = np.fft.irfft(spec, n=m)
    return np.arange(m) * (length / m), z


@dataclasses.dataclass(frozen=True, eq=False)
class RoadProfile:
    """Elevation of one or more profile lines along the distance.

    Attributes
    ----------
    s : ndarray, shape (m,)
        Uniform distance grid [m] starting at 0.
    z : dict of str -> ndarray
        Elevation [m] per line ("left", "right" or "centre").
    length : float
        Profile length [m]; a periodic profile repeats with this period.
    periodic : bool
        Wrap distances (closed circuit) instead of clipping them.
    """

    s: np.ndarray
    z: dict
    length: float
    periodic: bool = True

    def elevation(self, line: str, s):
        """Elevation [m] of ``line`` at distances ``s`` [m] (linear interpolation)."""
        if line not in self.z:
            raise InputError(f"no profile line {line!r}", field="line",
                             expected="one of " + ", ".join(self.z))
        s = np.asarray(s, dtype=float)
        if self.periodic:
            grid = np.append(self.s, self.length)
            vals = np.append(self.z[line], self.z[line][0])
            return np.interp(np.mod(s, self.length), grid, vals)
        return np.interp(s, self.s, self.z[line])

    @property
    def main_line(self) -> str:
        """The line a single-track model drives on: "centre" if present, else "left", else the first."""
        for name in ("centre", "left"):
            if name in self.z:
                return name
        return next(iter(self.z))

    def height(self, s):
        """Elevation [m] of :attr:`main_line` at ``s`` [m] (the single-track road input)."""
        return self.elevation(self.main_line, s)

    def axle_inputs(self, s, wheelbase: float, line: str | None = None):
        """Front and rear wheel inputs of one side: ``z(s)`` and ``z(s - wheelbase)`` [m].

        ``s`` is the front axle's distance [m]; ``line`` defaults to :attr:`main_line`.
        """
        line = line or self.main_line
        s = np.asarray(s, dtype=float)
        return self.elevation(line, s), self.elevation(line, s - wheelbase)

    def wheel_inputs(self, s, wheelbase: float) -> dict:
        """Inputs of the four wheels: keys ``front_left, front_right, rear_left, rear_right`` [m].

        ``s`` is the front axle's distance [m]; the rear wheels run ``wheelbase``
        [m] behind on the same lines.  With a single "centre" line all four
        wheels share it.
        """
        left = "left" if "left" in self.z else next(iter(self.z))
        right = "right" if "right" in self.z else left
        fl, rl = self.axle_inputs(s, wheelbase, left)
        fr, rr = self.axle_inputs(s, wheelbase, right)
        return {"front_left": fl, "front_right": fr, "rear_left": rl, "rear_right": rr}


def generate(length, *, g0, waviness, seed, omega_ref=1.0, ds=0.05, band=(0.01, None),
             lines=("left", "right"), periodic=True) -> RoadProfile:
    """Synthesise a :class:`RoadProfile` from a power-law PSD (see module docstring).

    Parameters
    ----------
    length : float
        Profile length [m] (the lap length for a circuit).
    g0, waviness, omega_ref : float
        PSD (eq. 4.8); see :func:`psd_spatial` and :func:`iso8608`.
    seed : int
        Seed; line ``i`` uses the i-th child of ``numpy.random.SeedSequence(seed)``.
    ds : float
        Spacing [m].
    band : (float, float or None)
        Spatial frequency band [cycle/m].
    lines : sequence of str
        Profile lines to generate.
    periodic : bool
        Treat the profile as periodic when it is evaluated.
    """
    children = np.random.SeedSequence(seed).spawn(len(lines))
    z = {}
    for line, child in zip(lines, children, strict=True):
        s, z[line] = synthesise(length, ds, g0, waviness, np.random.default_rng(child), omega_ref, band)
    return RoadProfile(s, z, float(length), periodic)


def load_profile(path: str | Path, *, periodic: bool = True) -> RoadProfile:
    """A measured profile from the CSV file ``path``: ``# s_m,z_m`` (one line, "centre") or
    ``# s_m,z_left_m,z_right_m``.

    ``s_m`` must increase; the samples are interpolated onto a uniform grid of
    their median spacing; the length is the last distance plus that spacing
    when periodic.
    """
    from inerter.track.io import read_columns

    cols = read_columns(path, ("s_m",), optional=("z_m", "z_left_m", "z_right_m"))
    s = cols["s_m"]
    if np.any(np.diff(s) <= 0):
        i = int(np.flatnonzero(np.diff(s) <= 0)[0])
        raise InputError(f"s_m does not increase at point {i + 1}", file=path, field="s_m",
                         expected="increasing distances")
    if "z_left_m" in cols and "z_right_m" in cols:
        raw = {"left": cols["z_left_m"], "right": cols["z_right_m"]}
    elif "z_m" in cols:
        raw = {"centre": cols["z_m"]}
    else:
        raise InputError("no elevation column", file=path, field="header",
                         expected="z_m or z_left_m,z_right_m")
    h = float(np.median(np.diff(s)))
    length = float(s[-1] - s[0] + (h if periodic else 0.0))
    m = int(round(length / h))
    grid = np.arange(m) * (length / m) if periodic else np.linspace(0.0, length, m + 1)
    z = {k: np.interp(grid, s - s[0], v) for k, v in raw.items()}
    return RoadProfile(grid, z, length, periodic)


def profile_from_config(node: ConfigNode, length: float, *, seed: int | None = None,
                        base_dir: Path | None = None) -> RoadProfile:
    """Build a profile from the config mapping ``node`` for a lap of ``length`` [m].

    Keys: exactly one of ``iso_class`` ("A".."H"), ``psd`` (mapping ``G0``
    [m^3], ``waviness``, ``reference`` [cycle/m, default 1]) or ``file``
    (CSV, see :func:`load_profile`; a relative path is read from ``base_dir``,
    the config's folder); for synthesis also ``seed`` (overridden by
    ``seed=``), ``ds`` [m, default 0.05], ``band`` [cycle/m, default
    [0.01, Nyquist]] and ``lines`` (default [left, right]).
    """
    given = [k for k in ("iso_class", "psd", "file") if k in node]
    if len(given) != 1:
        raise node.error("iso_class", f"got {given or 'none'}",
                         expected="exactly one of iso_class, psd, file")
    if given == ["file"]:
        path = Path(node.string("file"))
        if base_dir is not None and not path.is_absolute():
            path = base_dir / path
        node.done()
        return load_profile(path)
    if given == ["iso_class"]:
        cls = node.string("iso_class", choices=list(ISO_8608_CLASSES))
        g0, waviness, ref = iso8608(cls)
    else:
        psd = node.sub("psd")
        g0 = psd.quantity("G0", "m^3", min=0, strict_min=True)
        waviness = psd.quantity("waviness", "1", min=0)
        ref = psd.quantity("reference", "1/m", default=1.0, min=0, strict_min=True)
        psd.done()
    cfg_seed = node.integer("seed", default=None, min=0)
    seed = cfg_seed if seed is None else seed
    if seed is None:
        raise node.error("seed", "missing required key", expected="an integer seed (or --seed)")
    ds = node.quantity("ds", "m", default=0.05, min=0, strict_min=True)
    band = node.quantities("band", "1/m", default=[0.01, 0.5 / ds], length=2, min=0)
    if not band[0] < band[1]:
        raise node.error("band", f"{band}", expected="[low, high] with low < high")
    lines = node.raw("lines", default=["left", "right"])
    if (not isinstance(lines, list) or not lines or any(x not in LINES for x in lines)
            or len(set(lines)) != len(lines)):
        raise node.error("lines", f"got {lines!r}",
                         expected="a list of distinct names from " + ", ".join(LINES))
    node.done()
    return generate(length, g0=g0, waviness=waviness, seed=seed, omega_ref=ref, ds=ds,
                    band=(band[0], band[1]), lines=tuple(lines))
