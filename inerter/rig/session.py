"""The four-post rig session data model of ``inerter-rig/1`` (``docs/rig-format.md``): corners,
channels, modes and sweeps, and the :class:`RigSession` with its static data, setups and runs.

Fields carry their unit in the name, all SI except frequencies in Hz.  Reading, writing and the
checks live in :mod:`inerter.rig.format` and :mod:`inerter.rig.checks`, which re-export these.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass, field

import numpy as np
import yaml

CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
#: channel quantity -> the ``units`` attribute its datasets must carry (SI).
CHANNELS: dict[str, str] = {
    "actuator_disp": "m",
    "pad_acc": "m/s^2",
    "pad_load": "N",
    "body_acc": "m/s^2",
    "hub_acc": "m/s^2",
    "strut_disp": "m",
}
#: mode -> post phasing (FL, FR, RL, RR).
MODES: dict[str, tuple[int, int, int, int]] = {
    "heave": (1, 1, 1, 1),
    "pitch": (1, 1, -1, -1),
    "roll": (1, -1, 1, -1),
    "warp": (1, -1, -1, 1),
}
SWEEPS: tuple[str, ...] = ("exponential-cpv",)
_STATIC_ATTRS = ("wheelbase_m", "track_front_m", "track_rear_m")


def channel_name(quantity: str, corner: str) -> str:
    """The dataset name of a channel, e.g. ``channel_name("body_acc", "FL") == "body_acc_FL"``."""
    return f"{quantity}_{corner}"


@dataclass
class RigStatic:
    """Static measurements of the car on the rig (``/static``).

    Attributes
    ----------
    corner_weight_kg : ndarray (4,)
        Corner weights [kg] (eq. 4.1-4.6 use them).
    installation_ratio : ndarray (4,)
        Wheel travel / damper-line travel [-].
    wheelbase_m, track_front_m, track_rear_m : float
        Geometry [m].
    unsprung_mass_kg : ndarray (4,) or None
        Measured unsprung masses [kg] (eq. 4.7), if measured.
    """

    corner_weight_kg: np.ndarray
    installation_ratio: np.ndarray
    wheelbase_m: float
    track_front_m: float
    track_rear_m: float
    unsprung_mass_kg: np.ndarray | None = None


@dataclass
class RigSetup:
    """One physical setup (``/setups/<id>``): settings as YAML text, inerters fitted or not."""

    description: str
    inerter_fitted: bool

    def settings(self) -> object:
        """The description parsed with ``yaml.safe_load``."""
        return yaml.safe_load(self.description)


@dataclass
class RigRun:
    """One swept-sine run (``/runs/<id>``).

    Attributes
    ----------
    mode : str
        ``heave``, ``pitch``, ``roll`` or ``warp`` (post phasing :data:`MODES`).
    amplitude_m : float
        Post displacement amplitude at ``f_start_hz`` [m] (file: ``amplitude_mm``).
    f_start_hz, f_end_hz : float
        Swept band [Hz], exponential sweep f = f0 k^t, eq. (4.12).
    duration_s : float
        Sweep duration [s].
    setup : str
        A key of :attr:`RigSession.setups`.
    signals : dict
        Quantity (a key of :data:`CHANNELS`) -> array (4, n) in SI, rows in :data:`CORNERS` order.
    sweep : str
        ``"exponential-cpv"`` (constant peak velocity).
    """

    mode: str
    amplitude_m: float
    f_start_hz: float
    f_end_hz: float
    duration_s: float
    setup: str
    signals: dict[str, np.ndarray]
    sweep: str = "exponential-cpv"

    @property
    def n_samples(self) -> int:
        """Samples per channel."""
        return int(next(iter(self.signals.values())).shape[-1]) if self.signals else 0

    def channel(self, quantity: str, corner: str) -> np.ndarray:
        """One channel, e.g. ``run.channel("hub_acc", "RL")`` [SI]."""
        return self.signals[quantity][CORNERS.index(corner)]


@dataclass
class RigSession:
    """A four-post rig session: static data, setups and runs, one sample rate for all channels."""

    sample_rate_hz: float
    vehicle: str
    static: RigStatic
    setups: dict[str, RigSetup]
    runs: dict[str, RigRun]
    created: str = field(default_factory=lambda: _dt.datetime.now(_dt.timezone.utc)
                         .isoformat(timespec="seconds"))

    def time(self, run_id: str) -> np.ndarray:
        """Sample times of a run [s], starting at 0."""
        return np.arange(self.runs[run_id].n_samples) / self.sample_rate_hz
