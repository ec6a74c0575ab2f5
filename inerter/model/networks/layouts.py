"""Named suspension layouts of the thesis, as network expressions.

=========  ===========================================================  ==============
name       expression                                                   source
=========  ===========================================================  ==============
type1      parallel(k_s, c_s, b_s)                                      eq. (5.5), fig. 5-8
bennett    parallel(k_s, series(c_s, k_tm))                             eq. (4.15), fig. 4-33
type2      series(k_i, parallel(k_s, series(c_s, k_m),                  fig. 5-21, table 5-11
           series(parallel(k_m2, c_m2), parallel(b_s, c_m3))))
=========  ===========================================================  ==============

Type 2 names (table 5-11): k_i installation stiffness, k_s spring, c_s damper
rate, k_m damper top mount, k_m2/c_m2 inerter top mount stiffness/damping,
b_s inertance, c_m3 inerter friction.  Bennett's model is the conventional
spring in parallel with a damper on a compliant top mount k_tm; its
admittance is ((k_s + k_tm) c_s s + k_s k_tm) / (s (c_s s + k_tm)), which is
the expression printed as eq. (4.15).  The thesis labels it K_dyn, but it is
F/v: the dynamic stiffness is s times it (eq. 5.4), and that is what
:meth:`Network.dynamic_stiffness` returns.

Section 7 of the thesis obtains the conventional suspension by setting the
inerter branch's dampers and inertance to 0 and its stiffnesses to 1; here
the branch is removed from the tree instead (``inerter=False``), which gives
the same admittance without placeholder values.
"""

from __future__ import annotations

from inerter.errors import InputError
from inerter.model.networks.network import parse_network, remove_inerters

LAYOUTS = {
    "type1": "parallel(k_s, c_s, b_s)",  # eq. (5.5)
    "bennett": "parallel(k_s, series(c_s, k_tm))",  # eq. (4.15)
    "type2": "series(k_i, parallel(k_s, series(c_s, k_m), "
             "series(parallel(k_m2, c_m2), parallel(b_s, c_m3))))",  # fig. 5-21
}


def layout_expression(name: str, inerter: bool = True, *, file=None, field=None) -> str:
    """The network expression of a named layout.

    Parameters
    ----------
    name : str
        One of ``LAYOUTS`` ("type1", "bennett", "type2").
    inerter : bool
        False gives the conventional suspension: the same layout with its
        inerter branch removed (:func:`remove_inerters`), e.g. type 2 ->
        ``series(k_i, parallel(k_s, series(c_s, k_m)))``.
    file, field : str, optional
        Where the name came from, for the error message.

    Raises
    ------
    InputError
        Unknown name (the message lists the valid ones).
    """
    if name not in LAYOUTS:
        raise InputError(f"unknown suspension layout {name!r}", file=file, field=field,
                         expected="one of " + ", ".join(LAYOUTS))
    text = LAYOUTS[name]
    if inerter:
        return text
    return remove_inerters(parse_network(text)).expression
