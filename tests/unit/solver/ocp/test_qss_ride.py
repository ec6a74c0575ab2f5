"""qss-ride: QSS with the expected grip and aero of a car on a rough road (docs/lts.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from inerter.model.vehicle.ride_link import with_ride
from inerter.solver.ocp import qss_ride as qr
from inerter.solver.ocp.lap import LapProblem, solve_lap
from inerter.solver.ocp.qss import QSSOptions, solve_qss
from inerter.track.road import RoadProfile, generate, iso8608

ROOT = Path(__file__).resolve().parents[4]
CAR = ROOT / "configs" / "cars" / "generic_formula.yaml"
RIDE = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


@pytest.fixture(scope="module")
def setup():
    from inerter.model.vehicle.car import load_car
    from inerter.model.vehicle.ride_link import load_ride
    from inerter.track.track import from_centreline

    car, _ = load_car(CAR)
    ride = load_ride(RIDE)  # the thesis test car's suspension (tables 5-7..5-11)
    # an oval-ish closed line of ~2 km: two straights and two hairpins of 60 m radius
    th = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    x = 600 * np.cos(th)
    y = 120 * np.sin(th)
    z = 0 * x
    line = from_centreline(x, y, z + 6, z + 6, closed=True, ds=5.0)
    return car, ride, line


def road(cls="B", length=2000.0, seed=3):
    g0, n, ref = iso8608(cls)
    return generate(length, g0=g0, waviness=n, seed=seed, omega_ref=ref, ds=0.1)


def test_zero_roughness_is_the_plain_qss(setup):
    car, ride, line = setup
    flat = RoadProfile(np.arange(20000) * 0.1, {"left": np.zeros(20000)}, 2000.0)
    grip = qr.ride_grip(ride, flat, 120.0)
    assert all(np.all(grip.sigma[k] == 0) for k in qr.SIGMA_KEYS)
    car_r, _ = with_ride(car, ride)
    plain = solve_qss(car_r, line, QSSOptions())
    rough0 = qr.solve_qss_ride(car_r, line, grip, QSSOptions())
    # same envelope up to the Gauss-Hermite weights' rounding (sum 1 - 1e-16)
    assert rough0["lap_time_s"] == pytest.approx(plain["lap_time_s"], rel=1e-9, abs=1e-9)
    np.testing.assert_allclose(rough0["v"], plain["v"], rtol=1e-9)


def test_road_psd_of_a_synthesised_iso_road():
    # the synthesis has exact amplitudes, so only the log-bin averaging of the power law
    # (1/12 decade bins: mean of Omega^-2 vs its geometric centre, < 1 %) separates them
    g0, n, ref = iso8608("C")
    om, g = qr.road_spatial_psd(road("C"))
    sel = (om > 0.05) & (om < 2.0)
    np.testing.assert_allclose(g[sel], g0 * (om[sel] / ref) ** -n, rtol=0.02)


def test_sigmas_equal_the_spectrum_objectives(setup):
    # the same integral as S1/S2 of inerter.objectives (eq. 7.4-7.13 on the ISO spectrum); the
    # grids differ (log 0.2-60 Hz here, linear there) and the road band (0.01-5 cycle/m) cuts
    # the profile PSD: 3 % covers both
    from inerter.objectives.model import ride_frfs
    from inerter.objectives.road import spectrum_objectives
    from inerter.track.road import psd_temporal

    _, ride, _ = setup
    speed = 30.0
    grip = qr.ride_grip(ride, road("C"), 60.0, dv=1.0)
    f = np.linspace(0.3, 60.0, 3000)
    frf = ride_frfs(ride, 2 * np.pi * f)
    g0, n, ref = iso8608("C")
    psd = psd_temporal(f, g0, n, speed, omega_ref=ref)
    a, b = float(ride.a), float(ride.b)
    for qf, key in ((1.0, "cpl"), (0.0, "cpl")):
        s = spectrum_objectives(frf, f, psd, speed=speed, a=a, b=b, w_front=1, w_rear=1,
                                q_front=qf, q_rear=1 - qf)
        axle = "front" if qf == 1.0 else "rear"
        assert grip._at(f"{key}_{axle}", speed) == pytest.approx(float(s[0]), rel=0.03)
        assert grip._at(f"rh_{axle}", speed) == pytest.approx(float(s[1]), rel=0.03)


def test_expectation_against_monte_carlo(setup):
    # a tyre with load sensitivity (Pacejka pDy2 < 0) at loads with and without lift-off: the
    # clipped expectations E[F(L+)], E[L+] against the MC means of 400k samples (5 standard
    # errors s/sqrt(N), + 1e-9 N); the potential is Fz E[F(L+)] / E[L+] (mean load preserved)
    car, _, _ = setup
    tyre = car.tyre_front
    rng = np.random.default_rng(7)
    fz = np.array([3000.0, 1500.0, 600.0, 200.0])
    sigma = np.full(4, 800.0)
    cx, cy, cl = qr.clipped_expectation(lambda L: (*tyre.peak_forces(L), L), fz, sigma)
    ex, ey = qr.expected_potentials(tyre, fz, sigma)
    np.testing.assert_allclose(ey, fz * cy / cl, rtol=1e-12)
    N = 400_000
    for i in range(len(fz)):
        load = np.maximum(fz[i] + sigma[i] * rng.standard_normal(N), 0.0)
        mx, my = tyre.peak_forces(load)
        for est, samples in ((cx[i], mx), (cy[i], my), (cl[i], load)):
            se = samples.std() / np.sqrt(N)
            assert abs(est - samples.mean()) < 5 * se + 1e-9
    # without lift-off the potential falls below the static one by exactly the quadratic term,
    # |dmu/dFz| sigma^2 (Pacejka D = (pDy1 + pDy2 dfz) Fz); with it, still below (load-weighted mu)
    _, py0 = tyre.peak_forces(5000.0)
    _, ey0 = qr.expected_potentials(tyre, 5000.0, 500.0)  # lift-off 10 sigmas away
    assert py0 - ey0 == pytest.approx(-tyre.pDy2 / tyre.fz0 * 500.0**2, rel=1e-9)
    _, py = tyre.peak_forces(fz)
    assert np.all(ey < py)


def test_aero_expectation_against_monte_carlo(setup):
    # 2 x 2 Gauss-Hermite on the car's ride-height map (cl x balance of quadratic fits, quartic):
    # MC with 400k samples, 5 standard errors plus 1e-4 relative for the quartic remainder
    car, _, _ = setup
    rng = np.random.default_rng(8)
    v, hf, hr, sf, sr, rho = 60.0, 0.045, 0.06, 0.004, 0.005, 0.6
    est = qr.expected_aero_forces(car.aero, v, hf, hr, sf, sr, rho)
    z1, z2 = rng.standard_normal((2, 400_000))
    dhf, dhr = sf * z1, sr * (rho * z1 + np.sqrt(1 - rho**2) * z2)
    mc = car.aero.forces(v, np.maximum(hf + dhf, 0), np.maximum(hr + dhr, 0))
    for e, m in zip(est, mc, strict=True):
        assert abs(float(e) - m.mean()) < 5 * m.std() / np.sqrt(m.size) + 1e-4 * abs(m.mean())


def test_rougher_road_is_slower(setup):
    car, ride, line = setup
    car_r, _ = with_ride(car, ride)
    opt = QSSOptions(v_max=100.0, dv=1.0, n_frac=17)
    plain = solve_qss(car_r, line, opt)["lap_time_s"]
    laps = [qr.solve_qss_ride(car_r, line, qr.ride_grip(ride, road(c), 100.0), opt)["lap_time_s"]
            for c in ("B", "D", "F")]
    assert plain < laps[0] < laps[1] < laps[2]


@pytest.mark.parametrize(("parameter", "values", "follows_j1"), [("c_s", np.linspace(600, 3000, 6), False),
                                                                ("b_s", np.linspace(0.0, 40.0, 6), True)])
def test_lap_responds_smoothly_and_with_the_sign_of_j1(setup, parameter, values, follows_j1):
    # mechanical grip only (constant aero at the static heights), ISO class D: a 6-point sweep
    # of the front damping / inertance gives a curve without jumps (see the cubic-fit check
    # below) and the lap time moves with J1 (more CPL variance -> slower) between the sweep's ends
    from inerter.model.vehicle.aero import ConstantAero
    from inerter.objectives.model import objective_values
    from inerter.objectives.study import ObjectiveSettings

    car, ride, line = setup
    clf, clr, cd = car.aero.areas(car.ride_height.front, car.ride_height.rear)
    car = car.replace(aero=ConstantAero(float(cd), float(clf), float(clr), car.aero.rho))
    opt = QSSOptions(v_max=100.0, dv=1.0, n_frac=17)
    rd = road("D")
    laps, j1 = [], []
    for x in values:
        r = ride.with_network_values("front", **{parameter: float(x)})
        c, _ = with_ride(car, r)
        laps.append(qr.solve_qss_ride(c, line, qr.ride_grip(r, rd, 100.0), opt)["lap_time_s"])
        j1.append(objective_values(ride, ObjectiveSettings(), [("front", parameter)], [[x]])[0, 0])
    laps = np.array(laps)
    assert np.ptp(laps) > 1e-3  # the suspension is seen (plain QSS: exactly 0)
    # no jumps: a cubic through the 6 points leaves residuals far below the range (a step of
    # the range's size leaves ~0.2 of it; the measured curves, monotone or with an inner
    # minimum, leave < 0.05)
    x = (values - values.mean()) / np.ptp(values)
    resid = laps - np.polyval(np.polyfit(x, laps, 3), x)
    assert np.abs(resid).max() < 0.1 * np.ptp(laps)
    if follows_j1:
        assert np.sign(laps[-1] - laps[0]) == np.sign(j1[-1] - j1[0])
    # front damping: J1 (front CPL variance) grows over the whole sweep, but the lap has an inner
    # optimum (59.3337 s at 1560 N s/m; both ends 59.3378 s): the lap also sees the rear axle,
    # which the front damper loads through pitch.  (Measured with the 50.5 % front weight of
    # table 5-7; with the 49.5 % the car YAML loader gave before session 2 it looked monotone.)


def test_lap_method_histories(setup):
    car, ride, line = setup
    from inerter.config import ConfigNode

    node = ConfigNode({"v_max": 100.0, "dv": 1.0, "n_frac": 17}, "<test>", "qss-ride")
    res = solve_lap("qss-ride", LapProblem(car, line, settings=node, ride=ride, road=road("C")))
    h = res.histories
    assert res.method == "qss-ride"
    for k in ("sigma_cpl_front", "sigma_cpl_rear", "sigma_rh_front", "sigma_rh_rear",
              "grip_factor_front", "grip_factor_rear"):
        assert h[k].shape == h["s"].shape and np.all(np.isfinite(h[k]))
    assert np.all(h["sigma_cpl_front"] > 0) and np.all(h["grip_factor_front"] < 1.0)
    with pytest.raises(Exception, match="needs the suspension"):
        solve_lap("qss-ride", LapProblem(car, line, road=road("C")))


@pytest.mark.parametrize(("parameter", "values"), [("c_s", np.linspace(600, 3000, 6)),
                                                   ("b_s", np.linspace(0.0, 40.0, 6))])
def test_lap_responds_smoothly_with_the_ride_height_map(setup, parameter, values):
    # the car's own ride-height aero map on an ISO B road (the demo's): smooth sweeps as above.
    # No J1 sign here: the ride-height variance's downforce change can outweigh the grip (the
    # inertance sweep gets faster while J1 grows).  Rougher roads (ISO D: sigma_rh ~ 2 cm, the
    # size of the ride heights at speed) zigzag by ~5 ms (docs/lts.md, limitations).
    car, ride, line = setup
    opt = QSSOptions(v_max=100.0, dv=1.0, n_frac=17)
    rd = road("B")
    laps = []
    for x in values:
        r = ride.with_network_values("front", **{parameter: float(x)})
        c, _ = with_ride(car, r)
        laps.append(qr.solve_qss_ride(c, line, qr.ride_grip(r, rd, 100.0), opt)["lap_time_s"])
    laps = np.array(laps)
    assert np.ptp(laps) > 2e-4
    # no jumps, by the cubic-fit check above (a second-difference bound failed the damping
    # sweep's smooth inner minimum once the braking table was solved exactly: 60.45876 ..
    # 60.45821 .. 60.45856 s)
    x = (values - values.mean()) / np.ptp(values)
    resid = laps - np.polyval(np.polyfit(x, laps, 3), x)
    assert np.abs(resid).max() < 0.1 * np.ptp(laps)
