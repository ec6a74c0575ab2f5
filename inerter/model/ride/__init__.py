"""Ride models: quarter (2 DOF), half (4 DOF, pitch plane) and full (7 DOF) car.

>>> from inerter.parameters import CarParameters
>>> from inerter.model.ride import full_car, half_car, quarter_car, frequency_response, simulate
>>> car = CarParameters.load("configs/cars/thesis_test_car.yaml")
>>> model = half_car(car)                              # or full_car(car), quarter_car(car, "FL")
>>> frf = frequency_response(model, freqs, outputs=["cpl", "ride_height"], inputs="heave")
>>> frf["cpl"]                                         # (freq, station, input) [N/m]
>>> res = simulate(model, t, road)                     # road (N, n_posts) [m]; nonlinear tyres
>>> res["cpl"]                                         # (N, station) dynamic contact load [N]

Coordinates are positive up (pitch nose up, roll left side up).  Each corner is any
network (:mod:`inerter.model.networks`) at the wheel after the installation-ratio frame
conversion, with an optional series installation spring; per axle an optional heave
element and anti-roll stiffness (see :mod:`inerter.parameters.car`).  Inputs are the
post (road) displacements [m].  Outputs (:data:`OUTPUTS`): ``body_acc``, ``hub_acc``
[m/s^2], ``cpl`` (dynamic contact-patch load) [N], ``tyre_deflection``, ``wheel_travel``,
``strut_disp`` [m], ``susp_force`` [N], ``ride_height`` [m] (eq. 4.22), ``heave_acc`` (CoG)
[m/s^2], ``pitch_acc``, ``roll_acc`` [rad/s^2], ``wdist`` [%] (eq. 4.23) and, in the FRF
only, ``apparent_mass``
[kg] (eq. 5.1), ``susp_dynamic_stiffness`` (eq. 4.13) and ``tyre_dynamic_stiffness``
(eq. 4.16) [N/m].  Models and results carry a leading batch axis only when the car is a
batch.  Time-domain runs use internal substeps automatically when a light hub would make
the explicit tyre correction unstable (``res.substeps``).

A car's ``sprung_submass`` is an extra coordinate ``submass`` on a spring and damper to the
body (thesis fig. 5-4; linear: FRFs and time domain); a corner's ``digressive`` damper law
adds its excess over the low-speed rate in the time domain only (:mod:`.dampers`; FRFs are
the small-amplitude linearisation).  See :mod:`inerter.parameters.car`.
"""

from inerter.model.ride.builders import full_car, half_car, quarter_car, quarter_car_model
from inerter.model.ride.frf import MODES, FrequencyResponse, frequency_response, input_matrix
from inerter.model.ride.model import OUTPUTS, RideModel
from inerter.model.ride.simulate import SimulationResult, simulate

__all__ = [
    "MODES",
    "OUTPUTS",
    "FrequencyResponse",
    "RideModel",
    "SimulationResult",
    "frequency_response",
    "full_car",
    "half_car",
    "input_matrix",
    "quarter_car",
    "quarter_car_model",
    "simulate",
]
