"""Ride frequency -> wheel rate -> spring rate (section 4.2.2, Table 4-6)."""

from __future__ import annotations

import numpy as np

from inerter.config.units import registry

#: Ride frequencies of Table 4-6 [Hz].
TABLE_4_6_FREQUENCIES = (1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 2.7, 2.8, 2.9, 3.0,
                         3.2, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0)


def wheel_rate(corner_mass, ride_frequency):
    """Wheel rate [N/m] giving ride frequency ``ride_frequency`` [Hz] to a corner mass [kg].

    ``k_w = m (2 pi f)^2``: the corner as an undamped SDOF (tyre taken rigid, as in Table 4-6).
    """
    return np.asarray(corner_mass, float) * (2.0 * np.pi * np.asarray(ride_frequency, float)) ** 2


def spring_rate(wheel_rate_n_m, installation_ratio):
    """Spring rate [N/m] along the unit for a wheel rate [N/m]: ``k_s = k_w IR^2``.

    ``IR`` is wheel travel / spring travel, so the spring sees 1/IR of the wheel's
    travel and its force acts through IR at the wheel.
    """
    return np.asarray(wheel_rate_n_m, float) * np.asarray(installation_ratio, float) ** 2


def spring_table(corner_mass: float, frequencies, installation_ratios) -> dict:
    """The Table 4-6 design matrix.

    Returns
    -------
    dict
        ``frequency_hz`` (n,), ``wheel_rate_n_mm`` (n,), ``installation_ratio`` (m,),
        ``spring_rate_n_mm`` (n, m), ``spring_rate_lbf_in`` (n, m).
    """
    f = np.asarray(frequencies, float)
    ir = np.asarray(installation_ratios, float)
    kw = wheel_rate(corner_mass, f)
    ks = spring_rate(kw[:, None], ir[None, :])
    lbf_in = registry().Quantity(1.0, "N/m").to("lbf/in").magnitude
    return {"corner_mass_kg": float(corner_mass), "frequency_hz": f, "wheel_rate_n_mm": kw / 1e3,
            "installation_ratio": ir, "spring_rate_n_mm": ks / 1e3, "spring_rate_lbf_in": ks * lbf_in}
