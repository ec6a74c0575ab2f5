"""refine's cars (to_cars) carry every effect: the ride model of the written car reproduces
refine's own kernel (submass off the CoG, installation spring split out, digressive law)."""

import dataclasses

import numpy as np

from inerter.model.ride import frequency_response, full_car
from inerter.parameters.car import CORNERS, CarParameters, Corner, NetworkSpec, TyreSpec
from inerter.solver.refine.build import to_cars
from inerter.solver.refine.data import CHANNELS, RunData
from inerter.solver.refine.kernel import predict
from inerter.solver.refine.model import RefineModel

EXPR = "series(k_i, parallel(k_s, c_s, b_s))"


def _template():
    net = NetworkSpec(EXPR, {"k_i": 1e6, "k_s": 3e4, "c_s": 1e3, "b_s": 5.0})
    tyre = TyreSpec("linear", {"k_t": 2e5, "c_t": 200.0})
    corners = {c: Corner(14.0, 1.5, net, tyre, static_load=800.0) for c in CORNERS}
    return CarParameters(
        250.0, 30.5, 28.0, 0.78, 0.785, 1.32, 1.21, corners, name="car / s", source="estimate"
    )


def _model():
    return RefineModel(
        sprung_mass=250.0,
        pitch_inertia=30.5,
        roll_inertia=28.0,
        a=0.78,
        b=0.785,
        track_front=1.32,
        track_rear=1.21,
        installation_ratio=np.array([1.5, 1.5, 1.6, 1.6]),
        unsprung_mass=np.array([14.0, 14.0, 15.0, 15.0]),
        static_load=np.full(4, 800.0),
        expression=EXPR,
        installation_spring="k_i",
        shared={
            "front": {"k_i": 1.2e6, "k_s": 38000.0, "c_s": 1200.0},
            "rear": {"k_i": 0.9e6, "k_s": 35000.0, "c_s": 1100.0},
        },
        inertance={"s": {"front": {"b_s": 10.0}, "rear": {"b_s": 20.0}}},
        fitted={"s": True, "c": False},
        tyre={
            "model": "linear",
            "front": {"k_t": 190000.0, "c_t": 250.0},
            "rear": {"k_t": 185000.0, "c_t": 250.0},
        },
        extra={
            "submass": {"mass": 30.0, "stiffness": 30.0 * (2 * np.pi * 9.0) ** 2, "damping": 400.0, "x": 0.5},
            # knees above the run's wheel velocity amplitude (0.05 m/s): the kernel's describing
            # function of the excess is then exactly zero, so the linear FRFs must agree
            "digressive": {
                "knee_front": 0.08,
                "c_high_front": 600.0,
                "knee_rear": 0.09,
                "c_high_rear": 500.0,
            },
        },
        effects=["installation_stiffness", "sprung_submass", "damper_digressive"],
    )


def _run(setup, pattern, f):
    post = np.outer(pattern, np.ones(f.size)).astype(complex)
    zeros = {q: np.zeros((4, f.size), complex) for q in CHANNELS}
    ones = {q: np.ones((4, f.size)) for q in CHANNELS}
    return RunData(
        "r",
        setup,
        "heave",
        0.01,
        f,
        post,
        zeros,
        ones,
        np.full((4, f.size), 1e-3),
        np.full((4, f.size), 0.05),
        float(f.size),
    )


def test_refined_cars_reproduce_the_kernel():
    m = _model()
    cars = to_cars(m, _template(), ["s", "c"])
    f = np.geomspace(0.5, 30, 40)
    for sid in ("s", "c"):
        car = cars[sid]
        fl = car.corners["FL"]
        assert fl.installation_stiffness == 1.2e6 and "k_i" not in fl.network.values
        assert ("b_s" in fl.network.values) == (sid == "s")
        assert fl.digressive.c_low == 1200.0 and fl.digressive.v_knee == 0.08
        assert car.corners["RR"].digressive.c_high == 500.0
        assert car.sprung_submass.mass == 30.0
        for pattern in ([1, 1, 1, 1], [1, 1, -1, -1], [1, -1, 1, -1]):
            p = predict(m, [_run(sid, pattern, f)])[0]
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
                # two implementations of the same linear model: round-off agreement
                assert np.allclose(p[q], ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max()), (sid, pattern, q)


def test_static_loads_kept_and_no_effects_no_fields():
    m = _model()
    m.extra = {}
    m.installation_spring = None
    car = to_cars(m, _template(), ["s"])["s"]
    assert car.sprung_submass is None and car.corners["FL"].digressive is None
    assert car.corners["FL"].installation_stiffness is None and "k_i" in car.corners["FL"].network.values
    np.testing.assert_array_equal(car.static_loads(), np.full(4, 800.0))
    assert dataclasses.asdict(car)["a"] == 0.78
