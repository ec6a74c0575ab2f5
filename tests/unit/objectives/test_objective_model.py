"""True-model objectives of a car: layouts, ride-model consistency, and S1/S2 against a time simulation."""

from pathlib import Path

import numpy as np
import pytest

from inerter.model.ride import frequency_response, half_car
from inerter.model.ride.simulate import simulate
from inerter.objectives.criteria import modal
from inerter.objectives.model import design_batch, layout_car, objective_values, ride_frfs
from inerter.objectives.road import ISO8608_CLASSES
from inerter.objectives.study import ObjectiveSettings
from inerter.parameters.car import CarParameters

CAR = Path(__file__).resolve().parents[3] / "configs" / "cars" / "thesis_test_car.yaml"
VARS = [("front", "c_s"), ("rear", "c_s"), ("front", "b_s"), ("rear", "b_s")]


@pytest.fixture(scope="module")
def car():
    return CarParameters.load(CAR)


def test_conventional_layout_has_no_inerter(car):
    conv = layout_car(car, False)
    for c in conv.corners.values():
        assert "b_s" not in c.network.values and "b_" not in c.network.expression
        assert "c_s" in c.network.values
    assert layout_car(car, True) is car


def test_heave_frf_matches_ride_heave_mode(car):
    f = np.linspace(0.5, 25, 40)
    frf = ride_frfs(car, 2 * np.pi * f)
    fr = frequency_response(half_car(car), f, outputs=["cpl"], inputs="heave")
    heave, _ = modal(*frf["cpl_front"], car.a, car.b)
    ch = fr.labels["cpl"].index("front")
    np.testing.assert_allclose(heave, fr["cpl"][:, ch, 0], rtol=1e-10)  # same linear solve


def test_batch_equals_single_evaluations(car):
    s = ObjectiveSettings(points=50)
    X = np.array([[900.0, 1500, 5, 30], [3000, 1000, 35, 2]])
    both = objective_values(car, s, VARS, X)
    one = np.vstack([objective_values(car, s, VARS, x[None]) for x in X])
    np.testing.assert_allclose(both, one, rtol=1e-12)
    assert both.shape == (2, 6) and np.all(both > 0)
    assert not np.allclose(both[0], both[1])


def test_inertance_raises_tyre_load_variation(car):
    # thesis 7.6.2: inerters raise dynamic tyre loads (hub mode less controlled) -> larger J1
    s = ObjectiveSettings(points=120)
    J = objective_values(car, s, VARS, np.array([[2000.0, 2000, 1, 1], [2000, 2000, 40, 40]]))
    assert J[1, 0] > J[0, 0]


def test_spectrum_objectives_match_time_simulation(car):
    """S1 and S2 (q_f = 1, q_r = 0) equal the RMS of a linear time simulation on a delayed road.

    The road is a random-phase multi-sine whose line powers are the trapezoid weights of the
    ISO class-A PSD on the objectives' frequency grid (period 10 s), the rear posts see it
    delayed by wb / V.  After 10 s of settling, the RMS over two whole periods equals the
    spectral integral up to the residual transient (decay of the slowest mode, < 0.1 %).
    """
    V = 40.0
    s = ObjectiveSettings(
        speed=V,
        q_front=1.0,
        q_rear=0.0,
        f_min=0.5,
        f_max=25.0,
        points=246,
        road={"kind": "iso8608", "class": "A"},
    )
    x = np.array([[1500.0, 1300, 10, 12]])
    S = objective_values(car, s, VARS, x)[0, 3:]
    one = design_batch(car, VARS, x)
    f = np.linspace(0.5, 25.0, 246)
    G = ISO8608_CLASSES["A"] * (f / V / 0.1) ** -2.0 / V
    w = np.full_like(f, f[1] - f[0])
    w[[0, -1]] /= 2
    amp = np.sqrt(2 * G * w)
    phase = np.random.default_rng(4).uniform(0, 2 * np.pi, f.size)
    tau = (car.a + car.b) / V
    dt = 1e-3
    t = np.arange(0, 30.0, dt)
    ramp = np.clip(t / 2.0, 0, 1)  # start from rest
    zf = ramp * (amp * np.cos(2 * np.pi * f * t[:, None] + phase)).sum(1)
    zr = ramp * (amp * np.cos(2 * np.pi * f * (t[:, None] - tau) + phase)).sum(1)
    res = simulate(
        half_car(one), t, np.column_stack([zf, zr])[None], outputs=["cpl", "ride_height"], nonlinear=False
    )
    keep = t >= 10.0
    ch = res.labels["cpl"].index("front")
    cpl = np.asarray(res["cpl"])[0, keep, ch]
    rh = np.asarray(res["ride_height"])[0, keep, res.labels["ride_height"].index("front")]
    # exact discretisation of the linear model; the FOH road rate at 1 kHz for lines up to 25 Hz
    # and the residual transient: measured 0.16 % (load) and 0.02 % (ride height); bound 0.5 %
    assert np.sqrt(np.mean((cpl - cpl.mean()) ** 2)) == pytest.approx(S[0], rel=5e-3)
    assert np.sqrt(np.mean((rh - rh.mean()) ** 2)) == pytest.approx(S[1], rel=5e-3)
