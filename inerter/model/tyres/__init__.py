"""Tyre models.  Vertical (ride) tyres live in :mod:`inerter.model.tyres.vertical`.

>>> tyre = make_vertical_tyre("exponential", {"a": 171e3, "b": 1250, "k_t0": 195e3,
...                                           "d": 3850, "n": 45, "c_t0": 200})
>>> tyre.force(x, v)          # dynamic contact force [N], x compression [m], v rate [m/s]
>>> tyre.linearised()         # (k [N/m], c [N s/m]) small-signal
>>> tyre_preset("thesis-table-5-6-front")
"""

from inerter.model.tyres.vertical import (
    TYRE_PARAMETER_SETS,
    VERTICAL_TYRES,
    ExponentialTyre,
    LinearTyre,
    VerticalTyre,
    exponential_damping,
    exponential_stiffness,
    make_vertical_tyre,
    register,
    tyre_preset,
)

__all__ = ["TYRE_PARAMETER_SETS", "VERTICAL_TYRES", "ExponentialTyre", "LinearTyre", "VerticalTyre",
           "exponential_damping", "exponential_stiffness", "make_vertical_tyre", "register", "tyre_preset"]
