"""Mechanical networks of springs, dampers and inerters.

>>> net = parse_network("series(k_i, parallel(k_s, c_s, b_s))")
>>> net.parameters
('k_i', 'k_s', 'c_s', 'b_s')
>>> Y = net.admittance(1j * omega, values)          # F/v [N s/m]
>>> K = net.dynamic_stiffness(omega, values)         # jw Y(jw) [N/m], eq. (5.4)
>>> num, den = net.rational(values)                  # exact polynomial coefficients
>>> ss = realise(net, values)                        # x' = A x + B v; F = C x + D v + b_direct v'

Modules: ``tree`` (nodes, zero pruning, inerter removal), ``parser`` (safe
recursive descent), ``polynomial`` (exact rational algebra), ``network``
(:class:`Network`), ``realisation`` (:class:`StateSpace`), ``layouts``
(thesis layouts type1, bennett, type2).
"""

from inerter.model.networks.layouts import LAYOUTS, layout_expression
from inerter.model.networks.network import UNITS, Network, parse_network, remove_inerters
from inerter.model.networks.realisation import StateSpace, realise

__all__ = ["LAYOUTS", "UNITS", "Network", "StateSpace", "layout_expression", "parse_network",
           "realise", "remove_inerters"]
