"""A network realisation's state at a compression and rate (network_state): against the
realisation integrated from rest, the network's own static stiffness, and in residualised
coordinates; the lap car's axles."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from inerter.model.networks import parse_network, realise
from inerter.model.vehicle.dynamics import IDX, N_MECH, residualise, static_state
from inerter.model.vehicle.network_state import rest_networks, rest_state, suspension_key

REPO = Path(__file__).resolve().parents[4]


def static_stiffness(A, B, C) -> float:
    """Force per unit compression of a realisation at rest [N/m] (``C P0 B``)."""
    return float(np.ravel(C) @ rest_state(A, B, 1.0, 0.0))

#: the thesis's type-1 network with its values (configs/cars/thesis_test_car.yaml, front), a
#: plain spring-damper and an inerter in series with a damper beside a spring (three integrators
#: of a different kind: the inerter's velocity state is damped, the springs are not)
NETWORKS = [
    ("parallel(k_s, series(c_s, k_m), series(parallel(k_m2, c_m2), parallel(b_s, c_m3)))",
     {"k_s": 38000.0, "c_s": 1200.0, "k_m": 225000.0, "k_m2": 187000.0, "c_m2": 380.0, "b_s": 8.6,
      "c_m3": 300.0}),
    ("parallel(k, c)", {"k": 30000.0, "c": 2000.0}),
    ("parallel(k, series(b, c), series(k2, c2))", {"k": 30000.0, "b": 20.0, "c": 3000.0, "k2": 90000.0,
                                                    "c2": 900.0}),
]


def _ramped(A, B, z0: float, v: float, t_hold: float):
    """The realisation integrated from rest: compression eased from 0 to ``z0`` over 2 s, then
    rising at ``v`` for ``t_hold`` s (an independent route to the state)."""
    def rate(t):
        return z0 * np.pi / 4 * np.sin(np.pi * t / 2) if t < 2.0 else v   # integral over [0, 2]: z0
    sol = solve_ivp(lambda t, x: A @ x + B * rate(t), (0.0, 2.0 + t_hold), np.zeros(len(B)),
                    method="LSODA", rtol=1e-11, atol=1e-13, max_step=0.01)
    return sol.y[:, -1], z0 + v * t_hold


@pytest.mark.parametrize("expr, values", NETWORKS)
def test_the_rest_state_is_the_state_integrated_from_rest(expr, values):
    # the damped modes have decayed after 1.5 s (slowest |Re lambda| here ~13 1/s: e^-20);
    # tolerance: the integrator's 1e-11 relative error on states of ~1e3 N
    r = realise(parse_network(expr), values)
    A, B, C = np.atleast_2d(r.A), np.ravel(r.B), np.ravel(r.C)
    x_ref, z = _ramped(A, B, 0.02, 0.05, 1.5)
    x = rest_state(A, B, z, 0.05)
    np.testing.assert_allclose(x, x_ref, rtol=1e-7, atol=1e-6)
    # at rest the force is the network's own static stiffness times the compression (eq. 5.4 at
    # omega -> 0: the parallel springs' sum; the series springs carry nothing through dampers)
    k_static = float(np.real(parse_network(expr).dynamic_stiffness(np.array([1e-7]), values)).ravel()[0])
    assert static_stiffness(A, B, C) == pytest.approx(k_static, rel=1e-9)
    assert float(C @ rest_state(A, B, 0.03, 0.0)) == pytest.approx(0.03 * k_static, rel=1e-9)


def test_the_force_does_not_depend_on_the_realisations_coordinates():
    # residualise() puts the state in Schur coordinates (and drops the fast modes, exact at DC):
    # the force at rest is the same in both; at a constant rate the kept modes' steady state too
    # (the dropped mode's quasi-static part is in D)
    expr, values = NETWORKS[0]
    r = realise(parse_network(expr), values)
    A, B, C, D = np.atleast_2d(r.A), np.ravel(r.B), np.ravel(r.C), float(np.ravel(r.D)[0])
    Ar, Br, Cr, Dr = residualise(A, B, C, D, 170.0)       # drops the 187.5 1/s branch
    assert Ar.shape[0] == A.shape[0] - 1
    for z, v in ((0.03, 0.0), (0.01, 0.2)):
        f_full = C @ rest_state(A, B, z, v) + D * v
        f_res = Cr @ rest_state(Ar, Br, z, v) + Dr * v
        assert f_res == pytest.approx(f_full, rel=1e-9)


@pytest.fixture(scope="module")
def models():
    from inerter.model.vehicle.car import load_car
    from inerter.parameters.car import CarParameters
    from inerter.solver.ocp.mloa_vehicle import model_from_car

    car = load_car(REPO / "configs" / "cars" / "generic_formula.yaml")[0]
    ride = CarParameters.load(REPO / "configs" / "cars" / "thesis_test_car.yaml")
    stiff = ride.with_network_values("front", k_s=1.25 * 38000.0).with_network_values(
        "rear", k_s=1.25 * 35500.0)
    return model_from_car(car, ride), model_from_car(car, ride), model_from_car(car, stiff)


def test_a_cars_axles_at_a_compression_carry_their_own_static_stiffness(models):
    base, same, stiff = models
    assert np.array_equal(suspension_key(base), suspension_key(same))
    assert not np.array_equal(suspension_key(base), suspension_key(stiff))
    x = static_state(stiff, 40.0)
    x[IDX["z_s"]], x[IDX["phi"]], x[IDX["z_uf"]], x[IDX["z_ur"]] = -0.03, 0.004, -0.004, -0.008
    y = rest_networks(stiff, x)
    np.testing.assert_array_equal(y[:N_MECH], x[:N_MECH])         # only the network states change
    c, k = stiff.chassis, N_MECH
    comps = (x[IDX["z_uf"]] - (x[IDX["z_s"]] - c.a * x[IDX["phi"]]),
             x[IDX["z_ur"]] - (x[IDX["z_s"]] + c.b * x[IDX["phi"]]))
    for s, comp in zip((stiff.front, stiff.rear), comps, strict=True):
        n = s.n_states
        force = float(np.ravel(s.C) @ y[k:k + n])
        assert force == pytest.approx(comp * static_stiffness(s.A, s.B, s.C), rel=1e-12)
        k += n
