"""Model validation against rig data (thesis section 5.5.3).

:mod:`.simulate` drives the ride model (time domain, nonlinear tyres and lift-off) with each
run's measured post displacements; :mod:`.compare` processes the simulated channels with the
same FRF estimator as the measurement and scores them channel by channel with the error
metrics of :mod:`.metrics` (eq. 5.11, 5.12); :mod:`.command` writes the
``inerter-validation/1`` artefact.
"""

from inerter.solver.validation.metrics import CHANNEL_METRIC, acceleration_error, channel_error, force_error

__all__ = ["CHANNEL_METRIC", "acceleration_error", "channel_error", "force_error"]
