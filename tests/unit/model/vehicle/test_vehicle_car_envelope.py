"""Car config loader, steady-state loads and the g-g-V envelope against closed forms."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from lap_cars import simple_car

from inerter.errors import InputError
from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.envelope import compute_ggv
from inerter.model.vehicle.loads import car_wheel_loads, wheel_loads

ROOT = Path(__file__).resolve().parents[4]
CARS = ROOT / "configs" / "cars"


def test_both_shipped_cars_load():
    f1, text = load_car(CARS / "f1_shanghai.yaml")
    assert "F1_Shanghai.ini" in text
    assert (f1.mass, f1.lf, f1.lr, f1.h_cog) == pytest.approx((733.0, 1.968, 1.632, 0.335))
    assert f1.aero.forces(1.0)[2] == pytest.approx(0.5 * 1.18 * 1.56)
    assert f1.gearbox.overall[0] == pytest.approx(25.0) and len(f1.gearbox.ratios) == 8
    assert f1.engine.full_power(11400 * math.pi / 30) == pytest.approx(575e3)
    assert f1.tyre_rear.rolling_radius(60 / 3.6) == pytest.approx(2.073 / (2 * math.pi))
    gen, _ = load_car(CARS / "generic_formula.yaml")
    assert gen.aero.depends_on_ride_height and gen.ride_height is not None
    assert gen.tyre_front.name == "pacejka" and gen.engine.name == "torque_map"


def _write(tmp_path, mutate, car="f1_shanghai.yaml"):
    data = yaml.safe_load((CARS / car).read_text())
    mutate(data)
    p = tmp_path / "car.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda d: d["mass"].update(totl=1), r"mass.totl: unknown key"),
        (lambda d: d["geometry"].pop("cog_height"), r"geometry.cog_height: missing required key"),
        (lambda d: d["mass"].update(total="733 m"), r"mass.total: '733 m' has the wrong dimension"),
        (lambda d: d["mass"].update(total=-1), r"mass.total: value -1 kg out of range"),
        (lambda d: d["aero"].update(model="cfd"), r"aero.model: unknown aero model 'cfd'"),
        (lambda d: d["powertrain"].update(drive="both"), r"powertrain.drive: unknown value 'both'"),
        (lambda d: d.update(ride="missing.h5"), r"ride: file not found"),
    ],
)
def test_bad_car_configs_name_file_and_field(tmp_path, mutate, match):
    with pytest.raises(InputError, match=match):
        load_car(_write(tmp_path, mutate))


@pytest.mark.parametrize(
    "mutate, match",
    [
        # each once ran into NaN in the g-g-V envelope and a traceback (docs/lts.md session 29)
        (lambda d: d["geometry"].update(cog_height="0.28 parsec"),
         r"geometry.cog_height: .*expected <= 1.565 m"),
        (lambda d: d["ride_height"].update(front="0.05 parsec"), r"ride_height.front: .*expected <= 1 m"),
        (lambda d: d["aero"]["polynomial"].update(h_rear_ref="1.5 m"),
         r"aero.polynomial.h_rear_ref: .*<= 1 m"),
        (lambda d: d["aero"]["polynomial"]["cl"].__setitem__(1, 1e12),
         r"aero.polynomial.cl: the map gives cl"),
        (lambda d: d["aero"]["polynomial"]["cd"].__setitem__(0, -2.0),
         r"aero.polynomial.cd: .*0 <= C_D x area"),
        (lambda d: d["aero"]["polynomial"]["balance"].__setitem__(0, 1e12), r"aero.polynomial.balance: "),
        # a front share of 3 (the rear lifting twice the total downforce) once drove a 296-s lap
        (lambda d: d["aero"]["polynomial"]["balance"].__setitem__(0, 3.0),
         r"aero.polynomial.balance: the map gives balance 2.97 .*a balance of -0.5 to 1.5"),
        (lambda d: d["aero"].update(area="30 m^2"), r"aero.area: value 30 m\^2 out of range"),
        (lambda d: d["geometry"].update(wheelbase="1.565 km"), r"geometry.wheelbase: .*expected <= 10 m"),
        (lambda d: d["tyres"]["rear"].update(radius="26 m"), r"tyres.rear.radius: .*expected <= 1.5 m"),
        # Magic Formula coefficients outside any published tyre's (MF_RANGES); dimensionless
        # values are printed without a unit
        (lambda d: d["tyres"]["front"].update(pDy1=-1.6),
         r"tyres.front.pDy1: value -1.6 out of range \(expected > 0\)"),
        (lambda d: d["tyres"]["front"].update(pKy1=-75.0), r"tyres.front.pKy1: value -75 out of range"),
        (lambda d: d["tyres"]["rear"].update(pCx1=1e12),
         r"tyres.rear.pCx1: value 1e\+12 out of range \(expected <= 2.5\)"),
        (lambda d: d["tyres"]["rear"].update(pTy2=0.0), r"tyres.rear.pTy2: value 0 out of range"),
        # a final drive of 1e12 ended as "QSS speed profile is not positive" (exit 1)
        (lambda d: d["powertrain"]["gearbox"].update(final_drive=1e12),
         r"powertrain.gearbox.final_drive: .*<= 50"),
        (lambda d: d["powertrain"]["gearbox"].update(final_drive=40.0),
         r"powertrain.gearbox.final_drive: first gear's overall ratio 110"),
        (lambda d: d["tyres"]["rear"].update(pEy1=float("nan")),
         r"tyres.rear.pEy1: got non-finite value nan \(expected a finite number\)"),
    ],
)
def test_absurd_geometry_and_aero_maps_are_refused(tmp_path, mutate, match):
    with pytest.raises(InputError, match=match):
        load_car(_write(tmp_path, mutate, "generic_formula.yaml"))


def test_constant_aero_areas_are_bounded(tmp_path):
    with pytest.raises(InputError, match=r"aero.cd_a: value 1e\+12 m\^2 out of range"):
        load_car(_write(tmp_path, lambda d: d["aero"].update(cd_a=1e12)))


def test_map_aero_needs_ride_heights(tmp_path):
    data = yaml.safe_load((CARS / "generic_formula.yaml").read_text())
    del data["ride_height"]
    p = tmp_path / "g.yaml"
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(InputError, match="ride_height"):
        load_car(p)


def test_wheel_loads_balance_forces_and_moments():
    m, g, lf, lr, h, tf, tr = 700.0, 9.81, 1.9, 1.7, 0.3, 1.6, 1.5
    df, dr, ax, ay, lltd = 3000.0, 4000.0, 5.0, 12.0, 0.55
    fl, fr, rl, rr = wheel_loads(m, g, lf, lr, h, tf, tr, lltd, df, dr, ax, ay)
    assert fl + fr + rl + rr == pytest.approx(m * g + df + dr)
    # pitch: moment of the loads about the CoG balances m ax h (aero acting at the axles)
    assert (rl + rr) * lr - (fl + fr) * lf == pytest.approx(m * ax * h + dr * lr - df * lf - m * g * 0.0)
    # roll: the lateral transfer moment is m ay h, shared lltd : 1 - lltd
    assert ((fr - fl) * tf / 2 + (rr - rl) * tr / 2) == pytest.approx(m * ay * h)
    assert (fr - fl) * tf / 2 == pytest.approx(lltd * m * ay * h)


def test_envelope_closed_forms_without_load_sensitivity():
    g = 9.81
    # no aero, constant mu: ay_max = mu g, pure braking = mu g (ideal distribution)
    ggv = compute_ggv(simple_car(), v_max=60.0)
    np.testing.assert_allclose(ggv.ay_max, 1.5 * g, rtol=1e-6)  # bisection to ~1e-8 relative
    np.testing.assert_allclose(
        ggv.ax_brk[:, 0], 1.5 * g, rtol=1e-9
    )  # fixed point: exact without load sensitivity
    # with downforce (no drag): mu (m g + q ClA) = m ay  ->  ay = mu (g + q ClA / m)
    car = simple_car(cl_a=4.0)
    ggv = compute_ggv(car, v_max=60.0)
    q = 0.5 * 1.2 * ggv.v**2
    np.testing.assert_allclose(ggv.ay_max, 1.5 * (g + q * 4.0 / car.mass), rtol=1e-6)
    # cornering speed on a circle of radius R: v^2 / R = mu (g + rho v^2 ClA / (2 m))
    R = 100.0
    v_exact = math.sqrt(1.5 * g * R / (1 - 1.5 * 1.2 * 4.0 * R / (2 * car.mass)))
    assert ggv.corner_speed(np.array([1 / R]))[0] == pytest.approx(
        v_exact, rel=1e-4
    )  # linear on a 0.5 m/s grid


def test_envelope_traction_limit_on_the_rear_axle():
    # rear-wheel drive, no aero: a_x = mu Fz_r / m with Fz_r = m (g lf + a_x h)/l  ->  closed form
    car = simple_car()
    ggv = compute_ggv(car, v_max=30.0, iterations=40)
    mu, l = 1.5, car.wheelbase
    ax = mu * 9.81 * car.lf / (l - mu * car.h_cog)
    i = np.searchsorted(ggv.v, 5.0)  # low speed: traction, not power, limits
    assert ggv.ax_acc[i, 0] == pytest.approx(ax, rel=1e-6)


def test_more_load_sensitivity_means_less_grip():
    # with Fz0 at the load floor, mu = mu0 + dmu (Fz - Fz0) < mu0 for every real load
    a = compute_ggv(simple_car(cl_a=4.0, fz0=30.0), v_max=80.0).ay_max
    b = compute_ggv(simple_car(cl_a=4.0, dmu=-5e-5, fz0=30.0), v_max=80.0).ay_max
    assert np.all(b < a)


def test_generic_car_ride_heights_drop_with_speed():
    car, _ = load_car(CARS / "generic_formula.yaml")
    fl, fr, rl, rr = car_wheel_loads(car, np.array([10.0, 40.0]), 0.0, 0.0)
    assert np.all(np.diff(fl + fr + rl + rr) > 0)
    from inerter.model.vehicle.loads import aero_state

    st = aero_state(car, np.array([5.0, 45.0]))
    assert st["h_front"][1] < st["h_front"][0] and st["h_rear"][1] < st["h_rear"][0]
    # consistency of the fixed point: heights reproduce the downforce that produced them
    df, dr, _ = car.aero.forces(45.0, st["h_front"][1], st["h_rear"][1])
    assert df == pytest.approx(st["down_front"][1], rel=1e-6)


def test_braking_limit_is_the_root_of_its_force_balance():
    # the braking table solves m b - R(b) = F_b(b) (brake capacity at the loads of a_x = -b) at
    # its first root from 0; the fixed-point iteration it replaced settled into a 2-cycle at
    # half the generic car's table (63 % low at v = 21 m/s, a_y = 0.94 ay_max; 28 % high at
    # 46 m/s, 0.24 ay_max), so check it against a scalar root
    from scipy.optimize import brentq

    from inerter.model.vehicle.envelope import _axle_potentials, _resistance, brake_capacity
    from inerter.model.vehicle.loads import aero_state

    car, _ = load_car(CARS / "generic_formula.yaml")
    ggv = compute_ggv(car)
    m, l = car.mass, car.wheelbase
    n_f, n_r = car.tyre_front.ellipse_exponent, car.tyre_rear.ellipse_exponent
    rng = np.random.default_rng(5)
    points = [(int(np.searchsorted(ggv.v, 21.0)), int(np.argmin(np.abs(ggv.frac - 0.94))))]
    picks = zip(rng.integers(4, len(ggv.v), 12), rng.integers(0, len(ggv.frac), 12), strict=True)
    points += [(int(i), int(j)) for i, j in picks]

    def excess(b, v, ay):
        """Brake capacity minus the brake force m b - R that a deceleration b needs [N]."""
        fyf, fyr = m * ay * car.lr / l, m * ay * car.lf / l
        r_mean = 0.5 * (car.tyre_front.rolling_radius(v) + car.tyre_rear.rolling_radius(v))
        aero = aero_state(car, v, -b)
        pot = _axle_potentials(car, v, -b, ay, aero, 1.0)
        fyf_pot, fyr_pot = pot["fy"][0] + pot["fy"][1], pot["fy"][2] + pot["fy"][3]
        res = _resistance(car, v, pot["fz"], aero["drag"])
        cap = brake_capacity(car, pot, fyf_pot, fyr_pot, fyf, fyr, r_mean, n_f, n_r)
        return float(cap - (m * b - res))

    for i, j in points:
        v, ay = ggv.v[i], ggv.frac[j] * ggv.ay_max[i]
        # the first root from 0 (harder braking from rest of the pedal): bracket it on a grid
        grid = np.linspace(0.0, 150.0, 1501)
        e = np.array([excess(b, v, ay) for b in grid])
        k = int(np.argmax(e < 0))
        exact = brentq(excess, grid[k - 1], grid[k], args=(v, ay), xtol=1e-12)
        # the fixed point is kept where its last step was under 1e-4 m/s^2 (B_SETTLED)
        assert ggv.ax_brk[i, j] == pytest.approx(exact, rel=1e-5, abs=1e-4), (v, ay)
