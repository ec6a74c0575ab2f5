"""Inertance of a ball-screw inerter (section 3.2, Table 4-4)."""

from __future__ import annotations

import numpy as np


def ballscrew_inertance(inertia, lead):
    """Inertance b [kg] of a flywheel of inertia ``inertia`` [kg m^2] on a screw of lead ``lead`` [m].

    ``b = I (2 pi / l)^2``  (eq. 3.6).  With l = 16 mm, 1.26 kg cm^2 gives 19.4 kg
    as in Table 4-4; the table's first row (0.63 kg cm^2 -> 8.6 kg) disagrees with
    eq. (3.6), which gives 9.7 kg: we compute 9.7 (see docs/thesis-notes.md).
    """
    return np.asarray(inertia, float) * (2.0 * np.pi / np.asarray(lead, float)) ** 2  # eq. (3.6)


def flywheel_inertia(inertance, lead):
    """Flywheel inertia [kg m^2] needed for inertance ``inertance`` [kg]: eq. (3.6) inverted."""
    return np.asarray(inertance, float) * (np.asarray(lead, float) / (2.0 * np.pi)) ** 2
