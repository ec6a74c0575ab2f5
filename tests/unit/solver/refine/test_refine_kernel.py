"""refine's frequency-domain model against independent references."""

import dataclasses

import numpy as np
import pytest

from inerter.model.ride import frequency_response, full_car
from inerter.model.tyres import make_vertical_tyre, tyre_preset
from inerter.parameters.car import CORNERS, CarParameters, Corner, NetworkSpec, TyreSpec
from inerter.solver.refine.data import CHANNELS, RunData
from inerter.solver.refine.kernel import bilinear_excess_gain, describing_tyre, predict
from inerter.solver.refine.model import RefineModel


def _car():
    corners = {}
    for c in CORNERS:
        front = c[0] == "F"
        corners[c] = Corner(
            unsprung_mass=14.0 if front else 15.0,
            installation_ratio=1.5,
            network=NetworkSpec(
                "parallel(k_s, c_s, b_s)", {"k_s": 38000.0, "c_s": 1200.0, "b_s": 10.0 if front else 20.0}
            ),
            tyre=TyreSpec("linear", {"k_t": 190000.0 if front else 185000.0, "c_t": 250.0}),
        )
    return CarParameters(
        sprung_mass=250.0,
        pitch_inertia=30.5,
        roll_inertia=28.0,
        a=0.78,
        b=0.785,
        track_front=1.32,
        track_rear=1.21,
        corners=corners,
    )


def _model(car):
    ax = {"front": "FL", "rear": "RL"}
    return RefineModel(
        sprung_mass=car.sprung_mass,
        pitch_inertia=car.pitch_inertia,
        roll_inertia=car.roll_inertia,
        a=car.a,
        b=car.b,
        track_front=car.track_front,
        track_rear=car.track_rear,
        installation_ratio=np.full(4, 1.5),
        unsprung_mass=np.array([14.0, 14.0, 15.0, 15.0]),
        static_load=np.full(4, 800.0),
        expression="parallel(k_s, c_s, b_s)",
        installation_spring=None,
        shared={a: {"k_s": 38000.0, "c_s": 1200.0} for a in ax},
        inertance={"s": {"front": {"b_s": 10.0}, "rear": {"b_s": 20.0}}},
        fitted={"s": True},
        tyre={
            "model": "linear",
            "front": {"k_t": 190000.0, "c_t": 250.0},
            "rear": {"k_t": 185000.0, "c_t": 250.0},
        },
    )


@pytest.mark.parametrize("pattern", [[1, 1, 1, 1], [1, 1, -1, -1], [1, -1, 1, -1]])
def test_predict_equals_ride_model_frf(pattern):
    """Same car, two implementations (ride.frequency_response: realised networks, its own
    coordinates and signs) -> agreement to round-off on every channel."""
    car = _car()
    f = np.geomspace(0.5, 30, 40)
    post = np.outer(pattern, np.ones(f.size)).astype(complex)
    run = RunData(
        "r",
        "s",
        "heave",
        0.01,
        f,
        post,
        {q: np.zeros((4, f.size), complex) for q in CHANNELS},
        {q: np.ones((4, f.size)) for q in CHANNELS},
        np.full((4, f.size), 1e-3),
        np.full((4, f.size), 0.05),
        float(f.size),
    )
    p = predict(_model(car), [run])[0]
    ex = frequency_response(
        full_car(car),
        f,
        outputs=["body_acc", "hub_acc", "cpl", "strut_disp"],
        inputs=np.array(pattern, float)[:, None],
    )
    for q, qe in (
        ("body_acc", "body_acc"),
        ("hub_acc", "hub_acc"),
        ("pad_load", "cpl"),
        ("strut_disp", "strut_disp"),
    ):
        ref = ex[qe][:, :, 0].T
        assert np.allclose(p[q], ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max()), q


def test_describing_tyre_matches_96_node_harmonic():
    tyre = tyre_preset("thesis-table-5-8-front")
    X = np.geomspace(1e-5, 5e-3, 30)
    V = X * 2 * np.pi * 12.0
    k, c = describing_tyre(tyre, X, V)
    k96, c96 = tyre.harmonic(X, V)
    # 16 Gauss nodes vs 96 on a smooth integrand: agreement well below 1e-6 relative
    assert np.allclose(k, k96, rtol=1e-6) and np.allclose(c, c96, rtol=1e-6)
    lin = make_vertical_tyre("linear", {"k_t": 2e5, "c_t": 300.0})
    k, c = describing_tyre(lin, X, V)
    assert np.allclose(k, 2e5) and np.allclose(c, 300.0)


@pytest.mark.parametrize("V", [0.02, 0.08, 0.3, 1.5])
def test_bilinear_gain_is_first_fourier_coefficient(V):
    """Independent check: the in-phase Fourier coefficient of the sampled excess force."""
    knee, dc = 0.05, -800.0
    t = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    v = V * np.sin(t)
    f = np.where(np.abs(v) > knee, np.sign(v) * dc * (np.abs(v) - knee), 0.0)
    b1 = 2 * np.mean(f * np.sin(t)) / V
    assert bilinear_excess_gain(V, knee, dc) == pytest.approx(b1, rel=1e-6, abs=1e-9)


def test_conventional_setup_drops_the_whole_inerter_branch():
    """Regression: without inerters the model uses remove_inerters(network) -- the series branch
    holding the inerter goes with its friction c_m3 (type 2, fig. 5-21), not just b_s = 0 (which
    left series(k_m2, c_m3) connected) -- and equals the ride model of that network."""
    car = _car()
    m = _model(car)
    m.expression = "parallel(k_s, c_s, series(k_m2, parallel(b_s, c_m3)))"
    for ax in ("front", "rear"):
        m.shared[ax].update(c_m3=500.0, k_m2=2e5)
    m.fitted = {"s": False}
    conv = {
        c: dataclasses.replace(v, network=NetworkSpec("parallel(k_s, c_s)", {"k_s": 38000.0, "c_s": 1200.0}))
        for c, v in car.corners.items()
    }
    f = np.geomspace(0.5, 30, 25)
    post = np.ones((4, f.size), complex)
    run = RunData(
        "r",
        "s",
        "heave",
        0.01,
        f,
        post,
        {q: np.zeros((4, f.size), complex) for q in CHANNELS},
        {q: np.ones((4, f.size)) for q in CHANNELS},
        np.full((4, f.size), 1e-3),
        np.full((4, f.size), 0.05),
        float(f.size),
    )
    p = predict(m, [run])[0]
    ex = frequency_response(full_car(car.replace(corners=conv)), f, outputs=["body_acc"], inputs="heave")
    assert np.allclose(p["body_acc"], ex["body_acc"][:, :, 0].T, rtol=1e-8)
