"""MLOA level 2 on a small circuit with the generic car and the thesis suspension; exact
derivatives of the closed-loop lap; the car adapter."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from lap_tracks import small_oval

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.model.vehicle.dynamics import IDX, static_state
from inerter.solver.ocp.mloa import MloaSettings, _drivers, solve_mloa
from inerter.solver.ocp.mloa_inputs import build_inputs
from inerter.solver.ocp.mloa_sim import ClosedLoopCar, jit_available
from inerter.solver.ocp.mloa_vehicle import model_from_car

REPO = Path(__file__).resolve().parents[4]
CAR = REPO / "configs" / "cars" / "generic_formula.yaml"
RIDE = REPO / "configs" / "cars" / "thesis_test_car.yaml"

# coarse settings for a fast test: 20 Hz resolved with 4 RK4 steps per period (the step is then
# set by the RK4 stability bound of the car), few iterations
COARSE = {"f_max": 20.0, "steps_per_cycle": 4.0, "max_iter": 4}
# the solved lap: the default 40 Hz step (at 20 Hz the closed-loop car is near the RK4 stability
# bound of its slip dynamics and its initial-guess lap is 24 % slower than the QSS, 6 % at 40 Hz)
# The session-2 speed tracker (no anti-windup, tanh saturation): these tests check the whole-lap
# IPOPT in 4 iterations, which reaches 16.63 s with it and 17.22 s with the default tracker (whose
# initial guess is better, but whose first IPOPT steps are not; the window solver gains with it),
# and its offsets on the pedal alone (offset_speed 0: with 3 m/s, 4 whole-lap IPOPT iterations end
# at 17.29 s, +3.3 %; the default window solver is tested in test_mloa_windows.py)
LAP = {"solver": "ipopt", "max_iter": 4,
       "speed_driver": {"model": "pid", "kd": "auto", "anti_windup": False, "saturation": "tanh",
                        "offset_speed": 0.0}}


@pytest.fixture(scope="module")
def small_track():
    """A 490 m oval (tests/helpers/lap_tracks.py)."""
    return small_oval()


@pytest.fixture(scope="module")
def quiet_run(car, small_track, tmp_path_factory):
    """The coarse lap solved in an empty working directory with stderr (fd 2) captured."""
    cwd = tmp_path_factory.mktemp("mloa_cwd")
    err = cwd.parent / "mloa_stderr.txt"
    old_cwd, old_fd = os.getcwd(), os.dup(2)
    try:
        os.chdir(cwd)
        with open(err, "w") as fh:
            os.dup2(fh.fileno(), 2)
            res = solve_mloa(car, small_track, LAP, ride=RIDE, progress=False)
    finally:
        os.dup2(old_fd, 2)
        os.close(old_fd)
        os.chdir(old_cwd)
    return res, sorted(os.listdir(cwd)), err.read_text()


@pytest.fixture(scope="module")
def lap(quiet_run):
    return quiet_run[0]


def test_solve_leaves_no_jit_files_in_the_cwd_and_prints_no_nan_warnings(quiet_run):
    # casadi's jit writes jit_tmp*.c / tmp_casadi_compiler_shell* into the cwd unless told
    # otherwise, and prints one "nlp_g failed: NaN detected" line per rejected line-search trial
    _, files, err = quiet_run
    assert files == []
    assert "NaN detected" not in err and "WARNING" not in err


def test_the_lap_reports_whether_its_steps_were_compiled(lap):
    # "compiled", "off" (jit false, or auto without a compiler) or "failed, interpreted" (auto
    # with a compiler that failed: ~5x slower, which a user should be able to see)
    assert lap["jit"] == ("compiled" if jit_available() else "off")


def test_jit_step_compiles_into_the_given_directory(car, tmp_path, monkeypatch):
    if not jit_available():
        pytest.skip("no C compiler for casadi's jit")
    monkeypatch.chdir(tmp_path)
    jit_dir = tmp_path / "jit"
    jit_dir.mkdir()
    st = MloaSettings.from_mapping(COARSE)
    loop = ClosedLoopCar(model_from_car(car, RIDE), *_drivers(st))
    step = loop.step_function(jit=True, jit_dir=str(jit_dir))
    assert any(f.suffix == ".so" for f in jit_dir.iterdir())
    assert [f.name for f in tmp_path.iterdir()] == ["jit"]
    del step


def test_lap_improves_on_the_initial_guess_within_track_limits(lap):
    assert lap["method"] == "mloa"
    # the car's side (CoG + the 1 m margin) inside the edges; the field added the margin again
    # before session 13 (a lap 5 cm inside reported +0.95 m)
    assert lap["within_track"] and -3.0 < lap["max_track_excess_m"] <= 1e-6
    assert lap["lap_time_s"] < lap["initial_guess_lap_time_s"]
    # 4 iterations are not a converged lap: reported as such, with the best lap found
    assert lap["converged"] is False and lap["iterations"] >= 1
    assert lap["reference_speed"] == "qss"


def test_the_lap_reports_its_own_cars_slip_bound(car, lap):
    """``slip_limit: auto``: the bound of this car at the speeds of this lap, between its
    tyres' latest peak at rest and at 80 m/s (times the factor)."""
    from inerter.solver.ocp.mloa_vehicle import auto_slip_limit

    f = MloaSettings().slip_peak_factor
    assert (auto_slip_limit(car, 0.0, f)["slip_limit"] < lap["slip_limit_rad"]
            < auto_slip_limit(car, 80.0, f)["slip_limit"])


def test_histories_are_consistent(lap):
    h = lap["histories"]
    n = lap["n_steps"] + 1
    for key in ("u", "n", "fz_f", "fz_r", "kappa_r_ss", "alpha_f_ss", "h_f", "h_r", "cl_a", "gear",
                "steer", "pedal", "x", "y", "t"):
        assert np.shape(h[key]) == (n,), key
    assert h["t"][-1] == pytest.approx(lap["lap_time_s"], rel=1e-12)
    assert np.all(np.diff(h["t"]) > 0)
    assert np.all(h["fz_f"] > 0) and np.all(h["fz_r"] > 0)
    assert set(np.unique(h["gear"])) <= set(range(1, 7))


def test_the_lap_reports_how_often_its_engine_ran_at_the_rev_limit(lap, car):
    """``rev_limit``: the engine speed from the rear-wheel spin and the gear at the road speed,
    counted at the limit (0.1 %); checked against the histories computed here without blending."""
    from inerter.solver.ocp.mloa_vehicle import rev_limit_report

    rl = lap["rev_limit"]
    h = lap["histories"]
    assert rl["steps"] == len(h["omega_r"]) and rl["limit_rad_s"] == car.engine.omega_max
    assert rl["limiter"] == ("fade" if car.engine.limiter_band > 0 else "cut")
    G = car.gearbox.overall[np.asarray(h["gear"], int) - 1]
    we = np.asarray(h["omega_r"]) * G
    # the lap's gear blends over +-0.6 m/s about a shift: away from shifts both agree
    assert rl["max_engine_speed_rad_s"] == pytest.approx(we.max(), rel=0.03)
    assert 0 <= rl["steps_at_limit"] <= rl["steps"]
    spin = rev_limit_report(car, np.full(4, 1e4), np.full(4, 20.0))     # wheels spun far over it
    assert spin["steps_at_limit"] == 4 and spin["max_engine_speed_rad_s"] > car.engine.omega_max
    # a power-curve engine clamps its speed and cuts nothing: no limiter to report on
    from inerter.model.vehicle.car import load_car

    f1 = load_car(Path(__file__).resolve().parents[4] / "configs" / "cars" / "f1_shanghai.yaml")[0]
    assert rev_limit_report(f1, np.full(4, 1e4), np.full(4, 20.0))["limiter"] == "none"


def test_a_lap_of_a_given_model_reports_its_rev_limit_from_the_car_behind_it(car, small_track):
    """``solve_mloa`` also takes a built SingleTrackModel; its lap reports the rev limit of the
    car behind the model's parts (it read the model as a car and failed before)."""
    from inerter.solver.ocp.mloa import lap_model
    from inerter.solver.ocp.mloa_vehicle import rev_limit_report

    settings = {**LAP, "solver": "lbfgsb", "max_iter": 0}
    model = lap_model(car, RIDE, MloaSettings.from_mapping(settings))
    res = solve_mloa(model, small_track, settings, progress=False)
    h = res["histories"]
    assert np.isfinite(res["lap_time_s"])
    assert res["rev_limit"] == rev_limit_report(car, h["omega_r"], h["speed"], MloaSettings().shift_blend)


def test_lap_time_is_near_the_qss_lap_on_the_same_line_limits(lap, car, small_track):
    from inerter.solver.ocp.mloa_inputs import default_lines, mcp_path
    from inerter.solver.ocp.qss import solve_qss
    qss = solve_qss(car, mcp_path(small_track, default_lines(small_track, MloaSettings())))["lap_time_s"]
    # the quasi-steady car on the minimum-curvature line within the same limits: 16.74 s.  The
    # transient car may beat it by what the single-track model gains (no lateral load transfer
    # on load-sensitive tyres) and its line choice (eps), ~3 %; issue #5 accepts -3 %/+2 %.  The
    # corner-searched PID lap is 17.38 s (+3.8 %), 4 iterations bring it to 16.75 s (+0.05 %)
    assert 0.97 * qss < lap["lap_time_s"] < 1.02 * qss, (lap["lap_time_s"], qss)
    assert lap["lap_time_s"] < lap["initial_guess_lap_time_s"]
    # 4 iterations are not a converged lap: reported as such, with the best lap found
    assert lap["converged"] is False and lap["iterations"] >= 1
    assert lap["reference_speed"] == "qss"


class SmoothParts:
    """Smooth force submodels (no gear steps, no table kinks): derivatives are exact everywhere."""

    def tyre_forces(self, axle, kappa, alpha, fz):
        return (1.5 * fz * ca.sin(1.6 * ca.atan(12.0 * kappa)) * ca.cos(ca.atan(8 * alpha)),
                1.5 * fz * ca.sin(1.4 * ca.atan(10.0 * alpha)) * ca.cos(ca.atan(8 * kappa)))

    def relaxation_lengths(self, axle, fz):
        return 0.15 + 0.0 * fz, 0.3 + 0.0 * fz

    def aero(self, h_f, h_r, speed):
        q = 0.5 * 1.225 * speed * speed
        return 1.0 * q, (1.3 - 5 * h_f) * q, (1.7 - 5 * h_r) * q

    def drive_torque(self, throttle, omega_r, speed):
        return throttle * 60e3 / ca.sqrt(speed * speed + 25.0) * 0.26

    def brake_torques(self, brake):
        return 0.68 * 2400 * brake, 0.32 * 2400 * brake

    def rolling_resistance(self, fz_total, speed):
        return 0.015 * fz_total


def test_gradient_of_the_closed_loop_lap_is_exact(car, small_track):
    # casadi's algorithmic derivative of the time over the first 60 m against central differences
    # of the same function (step 1e-4 in the pedal: truncation ~1e-8 relative), with smooth
    # submodels (gear steps and table kinks make one-sided derivatives differ)
    st = MloaSettings.from_mapping(COARSE)
    base = model_from_car(car, RIDE)
    model = dataclasses.replace(base, parts=SmoothParts())
    loop = ClosedLoopCar(model, *_drivers(st))
    inp = build_inputs(loop, small_track, st, v_ref=(np.array([0.0, 1.0]), np.array([20.0, 20.0])))
    K = int(np.searchsorted(inp.nodes, 60.0))
    p, m = inp.n_controls, inp.n_sections
    Y = ca.MX.sym("y", p + m)
    pd = inp.pd_symbolic(Y[:p], Y[p:])[:, :K]
    X = loop.step_function().mapaccum(K)(ca.DM(static_state(model, 20.0)), ca.DM(inp.pn[:, :K]), pd,
                                         ca.DM(inp.h[:K]).T)
    T = X[IDX["t"], -1]
    f = ca.Function("f", [Y], [T])
    g = ca.Function("g", [Y], [ca.gradient(T, Y)])
    y0 = np.concatenate([np.full(p, 0.4), np.full(m, 0.3)])
    grad = np.asarray(g(y0)).ravel()
    for j in (0, 1):
        e = np.zeros(p + m)
        e[j] = 1e-4
        fd = (float(f(y0 + e)) - float(f(y0 - e))) / 2e-4
        assert grad[j] == pytest.approx(fd, rel=1e-5, abs=1e-9)
    assert grad[0] < 0   # more throttle at the start is faster


def test_pedal_offset_shifts_the_tracked_reference_so_the_integral_keeps_it(car, small_track):
    # PidSpeed.offset_speed: the closed loop tracks V_ref + offset_speed * u_offset.  A car running
    # exactly that much above the reference has no speed error, so the integral does not wind
    # down and take the offset back (it does with offset_speed 0, eq. 6.39 as printed; anti-windup
    # off, so the rate is the error itself)
    v_ref, u_off = 20.0, 0.5
    rates = {}
    for c in (0.0, 3.0):
        st = MloaSettings.from_mapping({**COARSE, "speed_driver": {"model": "pid", "offset_speed": c,
                                                                    "anti_windup": False}})
        loop = ClosedLoopCar(model_from_car(car, RIDE), *_drivers(st))
        inp = build_inputs(loop, small_track, st, v_ref=(np.array([0.0, 1.0]), np.array([v_ref, v_ref])))
        n_num = inp.pn.shape[0] // 3
        pd = inp.pd_numeric(np.full(inp.n_controls, u_off), inp.eps_initial)[:loop.layout.n_dec, 0]
        x = np.append(static_state(loop.model, v_ref + 3.0 * u_off), 0.0)
        dx, out = loop.rhs(ca.DM(x), ca.DM(inp.pn[:n_num, 0]), ca.DM(pd), True)
        rates[c] = float(dx[-1]) / float(out["f_ts"])        # d(integral)/dt [m/s] = speed error
        if c:
            assert float(out["u_tb"]) == pytest.approx(u_off, abs=1e-9)   # no error: the offset alone
    assert rates[3.0] == pytest.approx(0.0, abs=1e-12)
    assert rates[0.0] == pytest.approx(-1.5, rel=1e-9)       # 3 m/s per unit x 0.5 above V_ref


def _shipped_cars() -> list[str]:
    """The car configs in configs/cars (the files with handling tyres; the rest are ride sets)."""
    import yaml

    return sorted(f.stem for f in (REPO / "configs" / "cars").glob("*.yaml")
                  if "tyres" in (yaml.safe_load(f.read_text()) or {}))


@pytest.mark.parametrize("name", _shipped_cars())
def test_the_default_slip_bound_lies_beyond_the_shipped_tyres_grip_peak(name):
    """The window NLPs' default bound (``slip_limit: auto``) may cut slides, never the grip:
    for every shipped car it is at least 1.3 x the slip angle of either axle's peak pure
    lateral force at 0.3-2 kN per wheel (the generic car's peak moves from 6.6 to 8.5 deg over
    it), found here by brute force, and at the loads up to 80 m/s (above every shipped car's top
    speed) it is the factor times the latest peak."""
    from inerter.model.vehicle.car import load_car
    from inerter.solver.ocp.mloa_vehicle import auto_slip_limit

    car = load_car(REPO / "configs" / "cars" / f"{name}.yaml")[0]
    st = MloaSettings()
    assert st.slip_limit == "auto"
    alpha = np.linspace(0.0, 0.6, 6001)
    peaks = []
    for tyre in (car.tyre_front, car.tyre_rear):
        for fz in (300.0, 1000.0, 2000.0):
            fy = np.asarray(tyre.forces(0.0 * alpha, alpha, fz)[1], float).ravel()
            i = int(np.argmax(fy))
            assert 0 < i < len(alpha) - 1                 # an interior peak, not the grid's end
            peaks.append(alpha[i])
    bound = auto_slip_limit(car, 80.0, st.slip_peak_factor)
    assert bound["slip_limit"] >= 1.3 * max(peaks)
    assert bound["slip_limit"] == pytest.approx(st.slip_peak_factor * bound["peak"])
    assert bound["peak"] >= max(peaks) - 1e-3


def test_car_adapter_needs_a_suspension_and_residualises_fast_modes(car):
    with pytest.raises(InputError, match="suspension"):
        model_from_car(car.replace(ride=None), None)
    model = model_from_car(car, RIDE)
    # the thesis network's installation springs in series with dampers relax at ~4400 1/s:
    # residualised, every kept network mode is below the 10 x 2 pi 40 Hz cut
    for axle in (model.front, model.rear):
        assert np.all(np.abs(np.linalg.eigvals(axle.A)) <= 2513.0)
    assert model.chassis.m_s == pytest.approx(car.mass - 58.0)   # unsprung 2 x 14 + 2 x 15 kg


def _pid_lap(car, track, road, steps_per_cycle):
    """A flying PID lap at 80 % of the QSS reference on ``road``: lap time and front tyre load."""
    from inerter.solver.ocp.mloa_inputs import default_lines, qss_reference
    from inerter.solver.ocp.mloa_sim import OUTPUT_NAMES
    st = MloaSettings(steps_per_cycle=steps_per_cycle)
    loop = ClosedLoopCar(model_from_car(car, RIDE), *_drivers(st))
    lines = default_lines(track, st)
    inp = build_inputs(loop, track, st, lines=lines, v_ref=qss_reference(car, track, lines), road=road)
    pn = inp.pn_scaled_reference(np.full_like(inp.nodes, 0.8))
    pd = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)
    sim = loop.step_function(pid=True).mapaccum(inp.n_steps)
    x = np.append(static_state(loop.model, 0.8 * float(inp.v_ref_nodes[0])), 0.0)
    x = np.asarray(sim(x, pn, pd, inp.h))[:, -1]
    x[IDX["t"]], x[-1] = 0.0, 0.0
    X = np.column_stack([x, np.asarray(sim(x, pn, pd, inp.h))])
    Y = np.asarray(loop.output_function(pid=True).map(inp.n_steps + 1)(
        X, np.column_stack([pn[:loop.layout.n_num], pn[-loop.layout.n_num:, -1]]),
        np.column_stack([pd[:loop.layout.n_dec], pd[-loop.layout.n_dec:, -1]])))
    return X[IDX["t"]], Y[OUTPUT_NAMES.index("fz_f")]


def _band_error(t, y, t_ref, y_ref, f_max):
    """RMS difference of two histories below ``f_max`` [Hz] over the reference's RMS there."""
    tu = np.arange(0.0, min(t[-1], t_ref[-1]), 1.0 / 400.0)

    def band(tt, yy):
        spec = np.fft.rfft(np.interp(tu, tt, yy) - np.mean(yy))
        spec[np.fft.rfftfreq(len(tu), 1.0 / 400.0) > f_max] = 0.0
        return np.fft.irfft(spec, len(tu))
    ref = band(t_ref, y_ref)
    return float(np.std(band(t, y) - ref) / np.std(ref))


def test_default_rk4_step_resolves_lap_time_and_tyre_load_against_a_fine_step(car, small_track):
    # the default step (4 per 40 Hz period, capped by the stability step) against 8x finer.
    # Smooth road: the RK4 error itself; lap time measured 1e-7 relative (1e-5 allowed), front
    # tyre load history 0.45 % of its spread (1 % allowed).  ISO B road: the road is sampled at
    # the RK4 sub-points, so content near and above the step's Nyquist frequency aliases into the
    # ride band and the error falls at first order: below 40 Hz measured 6.2 % (default),
    # 2.4 % (8 steps), 1.2 % (16 steps); 8 % allowed, and 8 steps must at least halve it (0.6).
    from inerter.track.road import generate, iso8608
    default = MloaSettings().steps_per_cycle
    t4, fz4 = _pid_lap(car, small_track, None, default)
    t32, fz32 = _pid_lap(car, small_track, None, 32.0)
    assert t4[-1] == pytest.approx(t32[-1], rel=1e-5)
    assert np.std(np.interp(t32, t4, fz4) - fz32) < 0.01 * np.std(fz32)
    assert len(t4) < 0.4 * len(t32)   # (the fine step is clipped at ds_min = 0.05 m)
    g0, w, oref = iso8608("B")
    road = generate(small_track.length, g0=g0, waviness=w, omega_ref=oref, seed=1)
    t4, fz4 = _pid_lap(car, small_track, road, default)
    t8, fz8 = _pid_lap(car, small_track, road, 2 * default)
    t32, fz32 = _pid_lap(car, small_track, road, 32.0)
    assert t4[-1] == pytest.approx(t32[-1], rel=1e-5)
    e4, e8 = _band_error(t4, fz4, t32, fz32, 40.0), _band_error(t8, fz8, t32, fz32, 40.0)
    assert e4 < 0.08 and e8 < 0.6 * e4


def test_warm_start_from_a_lap_reproduces_it(lap, car, small_track):
    # the decision of the 4-iteration lap, replayed through a fresh flying start with no
    # iterations: the same controls on the same car give the same lap (the flying start is
    # recomputed, so to a few milliseconds, not bit for bit)
    again = solve_mloa(car, small_track, {**LAP, "max_iter": 0}, ride=RIDE, progress=False,
                       warm=lap["warm"])
    assert again["started_from"] == "warm"
    assert again["lap_time_s"] == pytest.approx(lap["lap_time_s"], abs=0.02)
    np.testing.assert_allclose(again["u_tb"], lap["u_tb"], atol=1e-9)


def _free_length_error(car, ride, res) -> list[float]:
    """Per axle, the largest |w'x - z| along the lap [m], the springs' offset from their free
    length: ``w`` spans the left null space of the axle's network matrix ``A``, scaled to
    ``w'B = 1`` (its springs: ``d/dt w'x = dz/dt``), ``z`` is the compression.  Zero when the
    springs are at their own free lengths (the state a network reaches from rest); RK4 keeps a
    linear invariant to round-off, so what it is at the start it stays all lap."""
    from scipy.linalg import null_space

    from inerter.solver.ocp.mloa import lap_model

    model = lap_model(car, ride, MloaSettings.from_mapping(LAP))
    h, c, out = res["histories"], model.chassis, []
    for tag, s, sign in (("f", model.front, -c.a), ("r", model.rear, c.b)):
        X = np.array([h[f"net_{tag}{i}"] for i in range(s.n_states)])
        z = h[f"z_u{tag}"] - (h["z_s"] + sign * h["phi"])
        W = null_space(np.atleast_2d(s.A).T)
        assert W.shape[1] == 1                      # one spring path per axle
        w = W[:, 0] / (W[:, 0] @ np.ravel(s.B))
        out.append(float(np.max(np.abs(w @ X - z))))
    return out


def test_a_warm_start_from_another_spring_keeps_this_cars_free_lengths(lap, car, small_track):
    # the base lap's start state carries its springs' forces at its compressions; a stiffer set-up
    # warm-started from it kept them before session 25 (its springs sat at the base's free
    # lengths all lap: on the Bahrain-like lap 3.8 / 7.8 mm off its own ride heights, -0.52 s
    # the wrong way); its network states are now its own (network_state.rest_networks).
    # Bound: 1e-8 m, round-off on compressions of ~0.04 m (the old warm start: 4-8 mm)
    from inerter.parameters.car import CarParameters

    ride = CarParameters.load(RIDE)
    stiff = ride.with_network_values("front", k_s=1.25 * 38000.0).with_network_values(
        "rear", k_s=1.25 * 35500.0)
    assert max(_free_length_error(car, ride, lap)) < 1e-8       # the cold lap: from rest
    again = solve_mloa(car, small_track, {**LAP, "max_iter": 0}, ride=stiff, progress=False,
                       warm=lap["warm"])
    assert again["started_from"] == "warm"
    assert max(_free_length_error(car, stiff, again)) < 1e-8


def _steer_at_20(model, track, steering: dict):
    """``steer(x)`` [rad]: the closed loop's road-wheel angle at the track's first node, 20 m/s
    reference, zero offsets, for the steering spec ``steering``."""
    st = MloaSettings.from_mapping({**COARSE, "steering": steering})
    loop = ClosedLoopCar(model, *_drivers(st))
    inp = build_inputs(loop, track, st, v_ref=(np.array([0.0, 1.0]), np.array([20.0, 20.0])))
    G = loop.output_function()
    L = loop.layout
    pn = inp.pn[:L.n_num, 0]
    pd = inp.pd_numeric(np.zeros(inp.n_controls), inp.eps_initial)[:L.n_dec, 0]
    i = list(G.name_out()).index("y")
    return lambda x: float(np.asarray(G(x, pn, pd)[i]).ravel()[0])


def test_yaw_damping_corrects_the_steering_about_the_line_yaw_rate(car, small_track):
    # steer(r) - steer(r + dr) = k_yaw dr while no saturation acts (small errors, 20 m/s)
    model = model_from_car(car, RIDE)
    steer_of = _steer_at_20(model, small_track, {"model": "preview", "k_yaw": 0.05})
    x = static_state(model, 20.0)
    steer = []
    for r in (0.0, 0.01):
        x[IDX["r"]] = r
        steer.append(steer_of(x))
    assert steer[0] - steer[1] == pytest.approx(0.05 * 0.01, rel=0.05)


def test_slip_compensation_adds_the_slip_angle_difference_to_the_steering(car, small_track):
    # steer(alpha_f, alpha_r) - steer(0, 0) = k (alpha_f - alpha_r): the understeer part of the
    # steady-state steer (the preview terms give l kappa); without it the closed loop's steer
    # does not depend on the slip states at all
    model = model_from_car(car, RIDE)
    diffs = {}
    for k in (0.0, 0.5):
        steer_of = _steer_at_20(model, small_track, {"model": "preview", "k_understeer": k})
        steer = []
        for af, ar in ((0.0, 0.0), (0.02, 0.005)):
            x = static_state(model, 20.0)
            x[IDX["alpha_f"]], x[IDX["alpha_r"]] = af, ar
            steer.append(steer_of(x))
        diffs[k] = steer[1] - steer[0]
    assert diffs[0.0] == 0.0
    assert diffs[0.5] == pytest.approx(0.5 * (0.02 - 0.005), rel=1e-9)
    # a loop gain of 1 or more (the front slip follows the steer about one to one) is refused
    msg = r"mloa.steering.k_understeer: 1.0 out of range \(expected >= 0 and < 1\)"
    with pytest.raises(InputError, match=msg):
        MloaSettings.from_config(ConfigNode({"steering": {"model": "preview", "k_understeer": 1.0}},
                                            "lts.yaml", "mloa"))


def test_a_line_holding_lap_carries_the_integral_through_the_solve(car, small_track):
    # the whole chain (guess, NLP, periodic start, result) with the extra closed-loop state
    res = solve_mloa(car, small_track, {**LAP, "solver": "lbfgsb", "max_iter": 2,
                                        "steering": {"model": "preview", "k_integral": 0.02}},
                     ride=RIDE, progress=False)
    z = res["histories"]["steer_integral"]
    n = res["histories"]["n"]
    assert z.shape == n.shape and np.all(np.isfinite(z)) and np.isfinite(res["lap_time_s"])
    assert np.max(np.abs(z)) > 0.01      # [m s]: the oval's arcs leave a path error to integrate
    assert "steer_integral" not in solve_mloa(car, small_track, {**LAP, "solver": "lbfgsb", "max_iter": 0},
                                              ride=RIDE, progress=False)["histories"]


def test_a_warm_start_whose_lap_spins_falls_back_to_an_initial_guess(lap, car, small_track, monkeypatch):
    # the lap evaluators' time and excess can stay finite after a spin (the bench's hairpin lap
    # warm from its base on an ISO C road: 29.93 s reported, 3699 nodes NaN): the states decide
    # (mloa._states_finite), and a warm start whose chosen lap does not keep them finite is
    # solved again from an initial guess of its own
    import inerter.solver.ocp.mloa as mloa_mod

    real, calls = mloa_mod._states_finite, []

    def first_spins(*args):
        calls.append(real(*args))
        return len(calls) > 1 and calls[-1]

    monkeypatch.setattr(mloa_mod, "_states_finite", first_spins)
    again = solve_mloa(car, small_track, {**LAP, "max_iter": 0}, ride=RIDE, progress=False,
                       warm=lap["warm"])
    assert calls == [True, True] and again["started_from"] == "initial guess"
    assert np.isfinite(again["lap_time_s"])


def test_the_auto_slip_bound_is_the_cars_own_above_the_floor(car):
    """``slip_limit: auto`` with ``slip_floor``: the larger of the floor and factor x the car's
    latest peak up to the lap's top reference speed; a fixed bound ignores both."""
    from types import SimpleNamespace

    from inerter.solver.ocp.mloa import _slip_limit
    from inerter.solver.ocp.mloa_vehicle import auto_slip_limit

    model = SimpleNamespace(parts=SimpleNamespace(car=car))
    st = MloaSettings()
    for v_top in (5.0, 45.0, 80.0):
        inp = SimpleNamespace(v_ref_nodes=np.array([0.5 * v_top, v_top, 0.8 * v_top]))
        own = auto_slip_limit(car, v_top, st.slip_peak_factor)["slip_limit"]
        got = _slip_limit(st, model, inp)
        assert got["slip_limit"] == pytest.approx(max(own, st.slip_floor), rel=1e-12)
        none = _slip_limit(MloaSettings(slip_floor=0.0), model, inp)
        assert none["slip_limit"] == pytest.approx(own, rel=1e-12)
    # at 5 m/s this car's tyres peak early (~6.8 deg): the floor holds; at 80 m/s its own is larger
    assert _slip_limit(st, model, SimpleNamespace(v_ref_nodes=np.array([5.0])))["slip_limit"] == st.slip_floor
    assert _slip_limit(st, model, SimpleNamespace(v_ref_nodes=np.array([80.0])))["slip_limit"] > st.slip_floor
    fixed = _slip_limit(MloaSettings(slip_limit=0.3, slip_floor=0.5), model,
                        SimpleNamespace(v_ref_nodes=[80.0]))
    assert fixed == {"slip_limit": 0.3}
    with pytest.raises(InputError, match=r"mloa.slip_floor"):
        MloaSettings.from_config(ConfigNode({"slip_floor": "2 rad"}, "lts.yaml", "mloa"))


def test_the_lap_is_solved_on_one_blas_thread(monkeypatch):
    """The lap does not depend on the machine's core count: the solve runs with the BLAS
    thread pools at one thread whatever the caller set (two threads changed the high-downforce
    car's config lap by 58 ms, docs/lts.md session 21)."""
    from threadpoolctl import threadpool_info, threadpool_limits

    import inerter.solver.ocp.mloa as M

    seen = {}

    def record(*args, **kwargs):
        seen["threads"] = [pool["num_threads"] for pool in threadpool_info()]
        return {"lap_time_s": 1.0}

    monkeypatch.setattr(M, "_solve_mloa", record)
    with threadpool_limits(limits=2):
        before = [pool["num_threads"] for pool in threadpool_info()]
        assert M.solve_mloa(None, None, {}) == {"lap_time_s": 1.0}
        after = [pool["num_threads"] for pool in threadpool_info()]
    assert 2 in before and after == before           # (the caller's two threads, given back)
    assert seen["threads"] and all(n == 1 for n in seen["threads"])
