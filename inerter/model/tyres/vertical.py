"""Vertical tyre models: dynamic contact force from dynamic deflection and its rate.

Every model is a small class registered by name in :data:`VERTICAL_TYRES`
and built with :func:`make_vertical_tyre`.  ``x`` is the dynamic tyre
deflection [m] about the static equilibrium, compression positive (x =
x_input - x_u, the negative of eq. 4.17's x_tyre; the models are odd in
(x, v), so the convention only fixes the sign of the force), ``v`` its rate
[m/s]; the force is the dynamic contact force [N] added to the static load.  Lift-off
(the total contact force cannot pull) is the ride simulation's business.

Units of the exponential model (eq. 5.7-5.8, table 5-6): the thesis prints
b in mm^-1 and n in s/mm, but with the printed numbers only 1/m and s/m are
physical -- b = 1250 1/m is a 0.8 mm decay length of the stiffness, whereas
1250 1/mm would be 0.8 micrometre; n = 45 s/m is a 22 mm/s decay velocity of
the damping.  The values are therefore read (and stored) in 1/m and s/m.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from inerter.config.node import ConfigNode
from inerter.config.units import to_si
from inerter.errors import InputError

#: name -> model class
VERTICAL_TYRES: dict = {}


def exponential_stiffness(x, a, b, k_t0):
    """Tyre stiffness of eq. (5.7), k_t = a exp(-b |x|) + k_t0 [N/m].

    Pure kernel for plotting and curve fitting; all arguments broadcast.

    Parameters
    ----------
    x : array_like
        Dynamic tyre deflection [m].
    a, k_t0 : array_like
        Initial stiffness above the floor and the floor [N/m].
    b : array_like
        Decay rate [1/m] (table 5-6's "mm^-1" read as 1/m).
    """
    return a * np.exp(-b * np.abs(x)) + k_t0  # eq. (5.7)


def exponential_damping(v, d, n, c_t0):
    """Tyre damping of eq. (5.8), c_t = d exp(-n |v|) + c_t0 [N s/m].

    Parameters
    ----------
    v : array_like
        Dynamic tyre deflection rate [m/s].
    d, c_t0 : array_like
        Initial damping above the floor and the floor [N s/m].
    n : array_like
        Decay rate [s/m] (table 5-6's "s/mm" read as s/m).
    """
    return d * np.exp(-n * np.abs(v)) + c_t0  # eq. (5.8)


def register(name: str):
    """Class decorator adding a vertical tyre model to :data:`VERTICAL_TYRES`."""
    def deco(cls):
        cls.name = name
        VERTICAL_TYRES[name] = cls
        return cls
    return deco


class VerticalTyre:
    """Base class.  Subclasses set ``PARAMETERS`` (name -> SI unit) and the curves.

    Parameters are keyword arguments in SI units, each >= 0 and at most its ``MAXIMA`` entry
    (if any).
    """

    name = ""
    PARAMETERS: dict = {}
    #: name -> largest plausible value (SI); a value past it is read as a unit slip
    MAXIMA: dict = {}

    def __init__(self, **params: float) -> None:
        for key in params:
            if key not in self.PARAMETERS:
                raise InputError(f"unknown parameter of the {self.name!r} tyre", field=key,
                                 expected="one of " + ", ".join(self.PARAMETERS))
        for key, unit in self.PARAMETERS.items():
            if key not in params:
                raise InputError(f"missing parameter of the {self.name!r} tyre", field=key,
                                 expected=f"a value in {unit}")
            val = float(params[key])
            hi = self.MAXIMA.get(key, np.inf)
            if not np.isfinite(val) or val < 0 or val > hi:
                raise InputError(f"value {val:g} out of range", field=key,
                                 expected=f">= 0 {unit}" if np.isinf(hi) else f"0 to {hi:g} {unit}")
            setattr(self, key, val)

    def as_dict(self) -> dict:
        """The parameters in SI units."""
        return {k: getattr(self, k) for k in self.PARAMETERS}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v:g}" for k, v in self.as_dict().items())
        return f"{type(self).__name__}({args})"

    def stiffness(self, x) -> np.ndarray:
        """Secant stiffness k_t(x) [N/m] at deflection ``x`` [m] (spring force = k_t(x) x)."""
        raise NotImplementedError

    def damping(self, v) -> np.ndarray:
        """Secant damping c_t(v) [N s/m] at deflection rate ``v`` [m/s] (damper force = c_t(v) v)."""
        raise NotImplementedError

    def force(self, x, v) -> np.ndarray:
        """Dynamic contact force [N]: k_t(x) x + c_t(v) v (broadcast over x and v)."""
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        return self.stiffness(x) * x + self.damping(v) * v

    def jacobian(self, x, v) -> tuple:
        """Tangent (dF/dx [N/m], dF/dv [N s/m]) for implicit integrators and linearisation."""
        raise NotImplementedError

    def linearised(self, x: float = 0.0, v: float = 0.0) -> tuple:
        """Equivalent linear tyre (k [N/m], c [N s/m]).

        With the defaults (x = v = 0) this is the small-signal linearisation
        about the static equilibrium; given a deflection amplitude ``x`` [m]
        and rate amplitude ``v`` [m/s] it is the secant (k_t(x), c_t(v)).
        """
        return float(self.stiffness(abs(x))), float(self.damping(abs(v)))

    def harmonic(self, x_amp, v_amp) -> tuple:
        """First-harmonic (describing-function) equivalent linear tyre.

        For x = X sin(wt) the in-phase part of the spring force and the
        quadrature part of the damper force give, per unit X and V = X w,

        ``k_eq(X) = (4/pi) int_0^{pi/2} k_t(X sin t) sin^2 t dt`` and
        ``c_eq(V) = (4/pi) int_0^{pi/2} c_t(V sin t) sin^2 t dt``,

        i.e. what a rig FRF reports as K_tyre = k_t + j w c_t (eq. 4.18-4.19,
        5.6) at that amplitude.  Gauss-Legendre quadrature with 96 nodes.

        Parameters
        ----------
        x_amp : array_like
            Deflection amplitude X >= 0 [m].
        v_amp : array_like
            Rate amplitude V >= 0 [m/s] (X w for a harmonic at w [rad/s]).

        Returns
        -------
        k_eq : ndarray [N/m]
        c_eq : ndarray [N s/m]
            Shapes of ``x_amp`` and ``v_amp``; at 0 they equal :meth:`linearised`.
        """
        t, w = _harmonic_nodes()
        x = np.abs(np.asarray(x_amp, dtype=float))[..., None] * np.sin(t)
        v = np.abs(np.asarray(v_amp, dtype=float))[..., None] * np.sin(t)
        weight = (4.0 / np.pi) * w * np.sin(t) ** 2
        return (np.sum(self.stiffness(x) * weight, axis=-1),
                np.sum(self.damping(v) * weight, axis=-1))


def _harmonic_nodes(n: int = 96):
    """Gauss-Legendre nodes and weights on [0, pi/2]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1.0) * np.pi / 4.0, w * np.pi / 4.0


@register("linear")
class LinearTyre(VerticalTyre):
    """Linear spring k_t [N/m] in parallel with a damper c_t [N s/m] (eq. 5.6 with constants)."""

    PARAMETERS = {"k_t": "N/m", "c_t": "N*s/m"}

    def stiffness(self, x):
        return np.full(np.shape(x), self.k_t)

    def damping(self, v):
        return np.full(np.shape(v), self.c_t)

    def jacobian(self, x, v):
        shape = np.broadcast_shapes(np.shape(x), np.shape(v))
        return np.full(shape, self.k_t), np.full(shape, self.c_t)


@register("exponential")
class ExponentialTyre(VerticalTyre):
    """Exponential nonlinear tyre of eq. (5.7)-(5.8) (Table 5-6).

    ``k_t(x) = a exp(-b |x|) + k_t0`` and ``c_t(v) = d exp(-n |v|) + c_t0``,
    ``F = k_t(x) x + c_t(v) v``: stiffness and damping decay with the
    instantaneous deflection and rate to the floors k_t0, c_t0.

    The tangent dF/dv = d e^{-n|v|} (1 - n|v|) + c_t0 is negative near
    |v| = 2/n when d e^{-2} > c_t0, as with the table 5-6 values (front: a
    minimum of about -320 N s/m at 44 mm/s): the damper force then falls with
    rate over a band.  That is the published law, kept as is; implicit
    integrators using :meth:`jacobian` should expect it.  The stiffness
    tangent stays positive while a e^{-2} < k_t0 (true for table 5-6).

    Parameters
    ----------
    a : float
        Initial stiffness above the floor [N/m].
    b : float
        Stiffness decay rate [1/m] (table 5-6 prints "mm^-1"; read as 1/m, see module doc).
    k_t0 : float
        Asymptotic stiffness [N/m].
    d : float
        Initial damping above the floor [N s/m].
    n : float
        Damping decay rate [s/m] (table 5-6 prints "s/mm"; read as s/m).
    c_t0 : float
        Asymptotic damping [N s/m].
    """

    PARAMETERS = {"a": "N/m", "b": "1/m", "k_t0": "N/m", "d": "N*s/m", "n": "s/m", "c_t0": "N*s/m"}
    #: b <= 1e5 1/m (a 10-micrometre decay length) and n <= 1e4 s/m (a 0.1 mm/s decay rate): the
    #: table 5-6 values (1250 1/m, 45 s/m) typed with the thesis's printed "mm^-1" / "s/mm" units
    #: give 1.25e6 1/m and 4.5e4 s/m, which these refuse.  The rig fits use the same ceilings.
    MAXIMA = {"b": 1e5, "n": 1e4}

    def stiffness(self, x):
        return exponential_stiffness(np.asarray(x, dtype=float), self.a, self.b, self.k_t0)  # eq. (5.7)

    def damping(self, v):
        return exponential_damping(np.asarray(v, dtype=float), self.d, self.n, self.c_t0)  # eq. (5.8)

    def jacobian(self, x, v):
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        # d/dx [a e^{-b|x|} x] = a e^{-b|x|} (1 - b|x|)
        dfdx = self.a * np.exp(-self.b * np.abs(x)) * (1.0 - self.b * np.abs(x)) + self.k_t0
        dfdv = self.d * np.exp(-self.n * np.abs(v)) * (1.0 - self.n * np.abs(v)) + self.c_t0
        return np.broadcast_arrays(dfdx, dfdv)


#: Published parameter sets (SI; b in 1/m, n in s/m -- see the module docstring).
#: Source: PhD thesis "Optimisation of Racing Car Suspensions featuring Inerters" (Oxford
#: Brookes University), table 5-6 (four-post-rig estimate from a 30 mm heave run with the
#: conventional suspension) and table 5-8 (tyre properties used in the validation of
#: section 5.5).  Table 5-8 prints the rear b as 1200 where table 5-6 prints 1400; both
#: are kept as printed.
TYRE_PARAMETER_SETS = {
    "thesis-table-5-6-front": ("exponential", dict(a=171000.0, b=1250.0, k_t0=195000.0,
                                                   d=3850.0, n=45.0, c_t0=200.0)),
    "thesis-table-5-6-rear": ("exponential", dict(a=178000.0, b=1400.0, k_t0=185000.0,
                                                  d=4100.0, n=50.0, c_t0=350.0)),
    "thesis-table-5-8-front": ("exponential", dict(a=171000.0, b=1250.0, k_t0=195000.0,
                                                   d=3850.0, n=45.0, c_t0=200.0)),
    "thesis-table-5-8-rear": ("exponential", dict(a=178000.0, b=1200.0, k_t0=185000.0,
                                                  d=4100.0, n=50.0, c_t0=350.0)),
}


def make_vertical_tyre(name: str, params, *, file=None, field=None) -> VerticalTyre:
    """Build the vertical tyre model ``name`` from its parameters.

    Parameters
    ----------
    name : str
        A key of :data:`VERTICAL_TYRES` ("linear", "exponential").
    params : mapping or ConfigNode
        Parameter name -> value.  Numbers are SI; unit strings ("171 N/mm",
        "1.25 1/mm") are converted.  From a ConfigNode each field is read with
        its unit (the caller still calls ``node.done()``).
    file, field : str, optional
        Where ``name`` came from, for error messages.

    Raises
    ------
    InputError
        Unknown model (listing the valid ones), unknown/missing parameter, bad value.
    """
    if name not in VERTICAL_TYRES:
        raise InputError(f"unknown vertical tyre model {name!r}", file=file, field=field,
                         expected="one of " + ", ".join(VERTICAL_TYRES))
    cls = VERTICAL_TYRES[name]
    if isinstance(params, ConfigNode):
        vals = {k: params.quantity(k, unit, min=0, max=cls.MAXIMA.get(k))
                for k, unit in cls.PARAMETERS.items()}
        return cls(**vals)
    if not isinstance(params, Mapping):
        raise InputError(f"got {type(params).__name__}", file=file, field=field,
                         expected="a mapping of tyre parameters")
    vals = {}
    for key, raw in params.items():
        unit = cls.PARAMETERS.get(key)
        if unit is None:
            raise InputError(f"unknown parameter of the {name!r} tyre", file=file, field=key,
                             expected="one of " + ", ".join(cls.PARAMETERS))
        vals[key] = to_si(raw, unit, file=file, field=key)
    try:
        return cls(**vals)
    except InputError as err:
        raise InputError(err.message, file=file, field=err.field, expected=err.expected) from None


def tyre_preset(name: str) -> VerticalTyre:
    """A published tyre parameter set by name (see :data:`TYRE_PARAMETER_SETS`)."""
    if name not in TYRE_PARAMETER_SETS:
        raise InputError(f"unknown tyre parameter set {name!r}", field="preset",
                         expected="one of " + ", ".join(TYRE_PARAMETER_SETS))
    model, params = TYRE_PARAMETER_SETS[name]
    return make_vertical_tyre(model, params)
