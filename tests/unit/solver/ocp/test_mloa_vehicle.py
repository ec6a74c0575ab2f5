"""The lap model built from a car file (``mloa_vehicle.model_from_car``) against the ride model.

Two code paths turn the same ride parameter set into vertical dynamics: the ride model's half
car (``inerter.model.ride``, used by rig, estimate and validate) and the 9-DOF lap model's axles
(``mloa_vehicle``: networks in the wheel frame, installation springs, exponential tyres
linearised by casadi).  Their damped vertical modes must agree.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from inerter.model.ride import half_car
from inerter.model.ride.statespace import state_space
from inerter.model.vehicle.aero import ConstantAero
from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.dynamics import vertical_modes
from inerter.model.vehicle.ride_link import load_ride
from inerter.solver.ocp.mloa_vehicle import model_from_car

REPO = Path(__file__).resolve().parents[4]
CAR = REPO / "configs" / "cars" / "generic_formula.yaml"
RIDE = REPO / "configs" / "cars" / "thesis_test_car.yaml"


def _modes(A):
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 1e-6]
    order = np.argsort(np.abs(lam))
    return np.abs(lam[order]) / (2 * np.pi), -lam[order].real / np.abs(lam[order])


@pytest.fixture(scope="module")
def lap_model():
    return model_from_car(load_car(CAR)[0], RIDE)


def test_lap_model_vertical_modes_equal_the_ride_models_half_car(lap_model):
    A = np.asarray(state_space(half_car(load_ride(RIDE))).A)
    f_ride, z_ride = _modes(A.reshape(A.shape[-2:]))
    # at walking pace the aero terms are ~1e-3 of the springs: the same six damped modes (body
    # heave and pitch 3.7 and 10.3 Hz, the two hubs 22 and 26 Hz with the tyres linearised at
    # static, and the two network modes near 39 Hz).  Measured: within 0.4 % in frequency and
    # 0.01 in damping ratio (the lap model residualises nothing below 400 Hz; the rest is the
    # aero stiffness at 5 m/s and the wheel-frame conversion's rounding).
    f_lap, z_lap = vertical_modes(lap_model, 5.0)
    assert len(f_lap) == len(f_ride) == 6
    np.testing.assert_allclose(f_lap, f_ride, rtol=0.01)
    np.testing.assert_allclose(z_lap, z_ride, atol=0.02)


def test_aero_stiffness_lowers_the_body_mode_at_speed(lap_model):
    # generic_formula.yaml's map gives more downforce as the car sinks (a negative heave
    # stiffness q A dC_L/dh): the body heave mode falls from 3.7 Hz at 5 m/s to about 3 Hz at
    # 60 m/s (fig. 6-33's ~3 Hz body mode); the hub modes stay within 1 %.
    f5, _ = vertical_modes(lap_model, 5.0)
    f60, _ = vertical_modes(lap_model, 60.0)
    assert f60[0] < f5[0] - 0.5 and 2.5 < f60[0] < 3.3
    np.testing.assert_allclose(f60[2:4], f5[2:4], rtol=0.01)
    # the same car with its static-height coefficients held constant: no change with speed
    car = load_car(CAR)[0]
    cf, cr, cd = car.aero.areas(car.ride_height.front, car.ride_height.rear)
    flat = model_from_car(car.replace(aero=ConstantAero(float(cd), float(cf), float(cr))), RIDE)
    np.testing.assert_allclose(vertical_modes(flat, 60.0)[0], vertical_modes(flat, 5.0)[0], rtol=1e-3)


def test_lap_masses_split_the_car_and_name_what_does_not_fit():
    import dataclasses

    from inerter.errors import InputError
    from inerter.solver.ocp.mloa_vehicle import lap_masses

    car, ride = load_car(CAR)[0], load_ride(RIDE)
    m_uf, m_ur, m_s, i_yy, i_zz = lap_masses(car, ride)
    corners = {c: float(ride.corners[c].unsprung_mass) for c in ("FL", "FR", "RL", "RR")}
    assert m_uf == pytest.approx(corners["FL"] + corners["FR"])
    assert m_s == pytest.approx(car.mass - sum(corners.values()))
    # the unsprung masses sit at the axles: the sprung body's yaw inertia is what is left
    assert i_zz == pytest.approx(car.yaw_inertia - m_uf * car.lf**2 - m_ur * car.lr**2)
    with pytest.raises(InputError, match="mass.yaw_inertia: not given"):
        lap_masses(dataclasses.replace(car, yaw_inertia=0.0), ride)
    with pytest.raises(InputError, match=r"mass.yaw_inertia: 1 kg\*m\^2 is too small"):
        lap_masses(dataclasses.replace(car, yaw_inertia=1.0), ride)
    with pytest.raises(InputError, match="ride.corners: unsprung masses"):
        lap_masses(dataclasses.replace(car, mass=10.0), ride)


def _pacejka_like(tyre, **changes):
    from inerter.model.vehicle.tyre import PacejkaTyre

    coef = {k: getattr(tyre, k) for k in (*PacejkaTyre._REQUIRED, *PacejkaTyre._OPTIONAL)}
    return PacejkaTyre(fz0=tyre.fz0, radius=tyre.radius, **{**coef, **changes})


def test_the_auto_slip_bound_is_the_factor_times_the_latest_peak_of_the_cars_tyres():
    """``slip_limit: auto``: factor x the slip angle of the latest lateral-force peak at the
    car's quasi-static wheel loads up to the lap's top speed.  The generic car's tyres have
    E = 0, so each peak is in closed form, a = tan(pi / 2C) / B (eq. 6.7), and grows with load:
    with constant aero the latest lies at top speed, half the axle's static load plus its
    downforce.  Tolerance 1e-4 rad: the peak finder's 2e-5 times the factor, and margin."""
    from inerter.errors import InputError
    from inerter.model.vehicle.tyre import FrictionEllipseTyre
    from inerter.solver.ocp.mloa_vehicle import auto_slip_limit

    car = load_car(CAR)[0]
    cf, cr, cd = car.aero.areas(car.ride_height.front, car.ride_height.rear)
    flat = car.replace(aero=ConstantAero(float(cd), float(cf), float(cr)))
    v, l, mg, q = 45.0, car.wheelbase, car.mass * car.gravity, 0.5 * flat.aero.rho * 45.0**2

    def closed_form(t, fz):
        K = t.pKy1 * t.fz0 * np.sin(2.0 * np.arctan(fz / (t.pKy2 * t.fz0)))
        B = K / (t.pCy1 * (t.pDy1 + t.pDy2 * (fz - t.fz0) / t.fz0) * fz)
        return np.tan(np.pi / (2.0 * t.pCy1)) / B

    assert car.tyre_front.pEy1 == 0.0 and car.tyre_rear.pEy1 == 0.0
    fz_f, fz_r = 0.5 * (mg * car.lr / l + q * float(cf)), 0.5 * (mg * car.lf / l + q * float(cr))
    peak_f, peak_r = closed_form(car.tyre_front, fz_f), closed_form(car.tyre_rear, fz_r)
    got = auto_slip_limit(flat, v, 1.35)
    assert got["slip_limit"] == pytest.approx(1.35 * max(peak_f, peak_r), abs=1e-4)
    assert got["fz"] == pytest.approx(fz_r if peak_r > peak_f else fz_f)
    # a rear tyre of 0.6 x the cornering stiffness peaks 1 / 0.6 x later: the bound follows it
    soft = flat.replace(tyre_rear=_pacejka_like(car.tyre_rear, pKy1=0.6 * car.tyre_rear.pKy1))
    got = auto_slip_limit(soft, v, 1.35)
    assert got["axle"] == "rear" and got["slip_limit"] == pytest.approx(1.35 * peak_r / 0.6, abs=1e-4)
    # the generic car as shipped (ride-height map): about session 20's fixed 0.2 rad, at which
    # the 25 database circuits were run
    assert 0.195 < auto_slip_limit(car, 45.5, 1.35)["slip_limit"] < 0.21
    # a tyre whose lateral force still rises at 0.6 rad: the bound must be given
    late = flat.replace(tyre_rear=FrictionEllipseTyre(fz0=1000.0, mu_x=1.5, mu_y=1.5, slip_angle_peak=0.9))
    with pytest.raises(InputError, match=r"mloa.slip_limit: the rear tyres .* no lateral-force peak"):
        auto_slip_limit(late, v, 1.35)
