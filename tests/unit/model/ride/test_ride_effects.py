"""Sprung submass (extra DOF) and digressive damper (time-domain correction) in the ride models."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from inerter.model.ride import frequency_response, full_car, half_car, quarter_car_model, simulate
from inerter.model.ride.dampers import bilinear_excess
from inerter.parameters import CarParameters
from inerter.parameters.car import DigressiveDamper, G, NetworkSpec, SprungSubmass, TyreSpec

ROOT = Path(__file__).resolve().parents[4]
THESIS_CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"

M_S, M_U, K_S, C_S, K_T, C_T = 300.0, 30.0, 40e3, 1500.0, 250e3, 100.0
SUB = SprungSubmass(mass=25.0, stiffness=25.0 * (2 * np.pi * 8.0) ** 2, damping=300.0)
NET = NetworkSpec("parallel(k_s, c_s)", {"k_s": K_S, "c_s": C_S})
TYRE = TyreSpec("linear", {"k_t": K_T, "c_t": C_T})


def _closed_form(f):
    """Quarter car + submass, hand-derived: eliminate the submass, then Cramer's rule.

    Body z_b (mass M_S - m), hub z_u, submass z_m on K_m = k + jw c to the body; post r = 1.
    z_m = K_m z_b / (K_m - w^2 m), so the body sees -w^2 m_b + K_s - w^2 m K_m / (K_m - w^2 m).
    """
    w = 2 * np.pi * f
    Ks, Kt = K_S + 1j * w * C_S, K_T + 1j * w * C_T
    Km = SUB.stiffness + 1j * w * SUB.damping
    Db = -(w**2) * (M_S - SUB.mass) + Ks - w**2 * SUB.mass * Km / (Km - w**2 * SUB.mass)
    Du = -(w**2) * M_U + Ks + Kt
    det = Db * Du - Ks**2
    zb, zu = Ks * Kt / det, Db * Kt / det
    return -(w**2) * zb, Kt * (1 - zu)


def test_submass_frf_matches_three_dof_closed_form():
    f = np.geomspace(0.5, 40, 200)
    model = quarter_car_model(M_S, M_U, NET, TYRE, submass=SUB)
    assert model.coords == ("body", "unsprung", "submass")
    frf = frequency_response(model, f, outputs=["body_acc", "cpl"])
    acc, cpl = _closed_form(f)
    # same algebra by a different route: agreement to round-off (1e-9 relative)
    np.testing.assert_allclose(frf["body_acc"][:, 0, 0], acc, rtol=1e-9)
    np.testing.assert_allclose(frf["cpl"][:, 0, 0], cpl, rtol=1e-9)
    # and the submass matters: near its 8 Hz mode the body response differs by > 10 %
    plain = frequency_response(quarter_car_model(M_S, M_U, NET, TYRE), [8.0], outputs=["body_acc"])
    assert abs(plain["body_acc"][0, 0, 0] / _closed_form(np.array([8.0]))[0][0] - 1) > 0.1


def test_locked_submass_leaves_the_declared_car():
    """A stiff submass (60 kHz) is rigid below 30 Hz: the full car must equal the car without it,
    which checks the body mass matrix diag(M, I) - m t t^T with x, y off the CoG."""
    car = CarParameters.load(THESIS_CAR)
    stiff = car.replace(sprung_submass=SprungSubmass(15.0, 15.0 * (2 * np.pi * 6e4) ** 2, 0.0, x=0.3, y=0.2))
    f = np.geomspace(0.5, 30, 40)
    for build in (full_car, half_car):
        a = frequency_response(build(car), f, outputs=["body_acc", "cpl"])
        b = frequency_response(build(stiff), f, outputs=["body_acc", "cpl"])
        # residual ~ (f / 60 kHz)^2 ~ 3e-7: 1e-5 relative to the largest value
        for q in ("body_acc", "cpl"):
            scale = np.max(np.abs(a[q]))
            assert np.max(np.abs(a[q] - b[q])) < 1e-5 * scale


def test_submass_time_domain_matches_frf_at_steady_state():
    car = CarParameters.load(THESIS_CAR)
    car = car.replace(sprung_submass=SprungSubmass(20.0, 20.0 * (2 * np.pi * 7.0) ** 2, 150.0, x=0.4, y=0.1))
    model = full_car(car)
    f0, fs, dur, amp = 7.0, 2000.0, 6.0, 1e-3
    t = np.arange(int(dur * fs)) / fs
    pattern = np.array([1.0, 0.6, -0.4, 0.2])  # excites heave, pitch and roll
    road = amp * np.sin(2 * np.pi * f0 * t)[:, None] * pattern
    vel = amp * 2 * np.pi * f0 * np.cos(2 * np.pi * f0 * t)[:, None] * pattern
    res = simulate(model, t, road, road_velocity=vel, outputs=["body_acc", "cpl"], nonlinear=False)
    frf = frequency_response(model, [f0], outputs=["body_acc", "cpl"], inputs=pattern[:, None])
    tail = t >= dur - 1.0  # 7 periods after ~5 s: transients (slowest pole ~1 Hz, zeta ~0.3) gone
    basis = np.stack([np.sin(2 * np.pi * f0 * t[tail]), np.cos(2 * np.pi * f0 * t[tail])], 1)
    for q in ("body_acc", "cpl"):
        coef, *_ = np.linalg.lstsq(basis, res[q][tail], rcond=None)
        H_time = (coef[0] + 1j * coef[1]) / amp  # sin -> 1, cos -> j
        H = frf[q][0, :, 0]
        # exact FOH discretisation of a sampled sine: error O((w dt)^2) ~ 5e-4 at 7 Hz, 2 kHz
        np.testing.assert_allclose(H_time, H, rtol=2e-3, atol=2e-3 * np.max(np.abs(H)))


def _ivp_quarter(t, r, rd, c_low, knee, c_high):
    """Independent reference: 2-DOF quarter car with a bilinear damper, scipy DOP853."""
    m_b = M_S

    def rhs(tt, y):
        zb, zu, vb, vu = y
        rr, rrd = np.interp(tt, t, r), np.interp(tt, t, rd)
        x, v = zu - zb, vu - vb
        av = abs(v)
        fd = c_low * v if av <= knee else np.sign(v) * (c_low * knee + c_high * (av - knee))
        F = K_S * x + fd
        Ft = K_T * (rr - zu) + C_T * (rrd - vu)
        return [vb, vu, F / m_b, (Ft - F) / M_U]

    sol = solve_ivp(
        rhs, (t[0], t[-1]), [0, 0, 0, 0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12, max_step=2e-4
    )
    zb, zu, vb, vu = sol.y
    body_acc = np.gradient(vb, t)
    cpl = K_T * (r - zu) + C_T * (rd - vu)
    return body_acc, cpl


def test_digressive_damper_matches_independent_integration():
    knee, c_high = 0.05, 400.0
    dig = DigressiveDamper(c_low=C_S, v_knee=knee, c_high=c_high)
    fs, dur = 5000.0, 1.5
    t = np.arange(int(dur * fs)) / fs
    f0, amp = 10.0, 3e-3  # post velocity 0.19 m/s: well above the knee
    ramp = np.minimum(t / 0.2, 1.0)
    r = amp * ramp * np.sin(2 * np.pi * f0 * t)
    rd = amp * (
        ramp * 2 * np.pi * f0 * np.cos(2 * np.pi * f0 * t) + (t < 0.2) / 0.2 * np.sin(2 * np.pi * f0 * t)
    )
    model = quarter_car_model(M_S, M_U, NET, TYRE, digressive=dig, static_load=1e6)  # no lift-off
    res = simulate(model, t, r, road_velocity=rd, outputs=["body_acc", "cpl", "susp_force"])
    acc_ref, cpl_ref = _ivp_quarter(t, r, rd, C_S, knee, c_high)
    lin = simulate(model, t, r, road_velocity=rd, outputs=["body_acc", "cpl"], nonlinear=False)
    for q, ref in (("body_acc", acc_ref), ("cpl", cpl_ref)):
        got, scale = res[q][5:-5, 0], np.max(np.abs(ref))
        err = np.max(np.abs(got - ref[5:-5])) / scale
        gap = np.max(np.abs(lin[q][5:-5, 0] - ref[5:-5])) / scale
        # explicit second-order correction at 5 kHz: ~1e-3 of the peak (np.gradient of the
        # reference velocity adds ~1e-4); the linear model (no excess) is off by > 10 %
        assert err < 5e-3, (q, err)
        assert gap > 0.1, (q, gap)
    # body equation m_b x_b'' = F: the suspension force (CPL - m_u x_u'') carries the excess
    sf = res["susp_force"][:, 0]
    np.testing.assert_allclose(M_S * res["body_acc"][:, 0], sf, rtol=0, atol=1e-8 * np.max(np.abs(sf)))


def test_digressive_frames_agree_and_frf_is_low_speed_linearisation():
    """Strut-frame values (rates x IR^2, knee / IR) give the wheel-frame car exactly; the FRF
    is the network's (c_low): the excess vanishes below the knee."""
    ir = 1.5
    wheel = quarter_car_model(
        M_S,
        M_U,
        NET,
        TYRE,
        installation_ratio=ir,
        digressive=DigressiveDamper(C_S, 0.05, 400.0),
        static_load=1e6,
    )
    strut = quarter_car_model(
        M_S,
        M_U,
        NET.scaled(ir**2),
        TYRE,
        installation_ratio=ir,
        network_frame="strut",
        digressive=DigressiveDamper(C_S * ir**2, 0.05 / ir, 400.0 * ir**2),
        static_load=1e6,
    )
    fs = 2000.0
    t = np.arange(3000) / fs
    r = 3e-3 * np.sin(2 * np.pi * 9.0 * t) * np.minimum(t / 0.2, 1)
    a = simulate(wheel, t, r, outputs=["body_acc"])["body_acc"]
    b = simulate(strut, t, r, outputs=["body_acc"])["body_acc"]
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.max(np.abs(a)))
    f = np.geomspace(1, 30, 20)
    plain = quarter_car_model(M_S, M_U, NET, TYRE, installation_ratio=ir, static_load=1e6)
    np.testing.assert_array_equal(frequency_response(wheel, f)["cpl"], frequency_response(plain, f)["cpl"])


def test_bilinear_excess_kernel():
    v = np.array([-0.3, -0.05, 0.0, 0.02, 0.2])
    # closed form: (c_high - c_low)(|v| - knee) sign(v) above the knee
    np.testing.assert_allclose(bilinear_excess(v, 0.1, -800.0), [160.0, 0.0, 0.0, 0.0, -80.0], atol=1e-12)


def test_half_car_merges_identical_digressive_corners():
    car = CarParameters.load(THESIS_CAR)
    dig = DigressiveDamper(car.corners["RL"].network.values["c_s"], 0.03, 500.0)
    corners = {
        k: dataclasses.replace(c, digressive=dig) if k[0] == "R" else c for k, c in car.corners.items()
    }
    dcar = car.replace(corners=corners)
    model = half_car(dcar)
    rear = [e for e in model.elements if e.digressive is not None]
    assert len(rear) == 1 and rear[0].digressive[0][0] == pytest.approx(2 * dig.c_low)
    t = np.arange(4000) / 2000.0
    road = 4e-3 * np.sin(2 * np.pi * 12.0 * t)[:, None] * np.minimum(t / 0.2, 1)[:, None] * [1.0, 1.0]
    a = simulate(model, t, road, outputs=["cpl"])["cpl"]
    # a full car in pure heave is the half car (left and right move together)
    full = simulate(full_car(dcar), t, road[:, [0, 0, 1, 1]], outputs=["cpl"])["cpl"]
    np.testing.assert_allclose(full[:, 2] + full[:, 3], a[:, 1], rtol=1e-6, atol=1e-6 * np.max(np.abs(a)))
    b = simulate(half_car(car), t, road, outputs=["cpl"])["cpl"]
    assert np.max(np.abs(a - b)) > 0.02 * np.max(np.abs(b))  # the law is active at these speeds


def test_batched_submass_rows_equal_single_cars():
    car = CarParameters.load(THESIS_CAR)
    assert full_car(car).coords[-1] == "unsprung_RR"  # no effect: no extra coordinate
    masses = np.array([5.0, 15.0, 30.0])
    batch = car.replace(sprung_submass=SprungSubmass(masses, 2e5, 300.0, x=0.1))
    f = np.geomspace(1, 30, 25)
    fb = frequency_response(full_car(batch), f, outputs=["body_acc", "cpl"], inputs="heave")
    for i, m in enumerate(masses):
        one = frequency_response(
            full_car(car.replace(sprung_submass=SprungSubmass(m, 2e5, 300.0, x=0.1))),
            f,
            outputs=["body_acc", "cpl"],
            inputs="heave",
        )
        np.testing.assert_allclose(fb["cpl"][i], one["cpl"], rtol=1e-10)
        np.testing.assert_allclose(fb["body_acc"][i], one["body_acc"], rtol=1e-10)
    assert car.static_loads().sum() == pytest.approx((250 + 2 * 14 + 2 * 15) * G, rel=1e-12)


def _ivp_series(t, r, rd, k_i, c_low, knee, c_high):
    """Exact reference with the bilinear damper INSIDE a series installation spring k_i:
    unit travel x_u, k_i (x - x_u) = k_s x_u + bilinear(x_u'), solved for x_u' by the
    inverse of the (monotone) bilinear law."""

    def inv(F):
        Fk = c_low * knee
        return F / c_low if abs(F) <= Fk else np.sign(F) * (knee + (abs(F) - Fk) / c_high)

    def rhs(tt, y):
        zb, zu, vb, vu, xu = y
        rr, rrd = np.interp(tt, t, r), np.interp(tt, t, rd)
        Fi = k_i * (zu - zb - xu)
        Ft = K_T * (rr - zu) + C_T * (rrd - vu)
        return [vb, vu, Fi / M_S, (Ft - Fi) / M_U, inv(Fi - K_S * xu)]

    sol = solve_ivp(
        rhs, (t[0], t[-1]), [0] * 5, t_eval=t, method="LSODA", rtol=1e-9, atol=1e-12, max_step=2e-4
    )
    zb, zu, vb, vu, xu = sol.y
    return K_T * (r - zu) + C_T * (rd - vu), xu


def _series_errors(k_i, knee=0.05, c_high=400.0):
    fs, dur = 5000.0, 1.5
    t = np.arange(int(dur * fs)) / fs
    ramp = np.minimum(t / 0.2, 1.0)
    w = 2 * np.pi * 10.0
    r = 3e-3 * ramp * np.sin(w * t)
    rd = 3e-3 * (ramp * w * np.cos(w * t) + (t < 0.2) / 0.2 * np.sin(w * t))
    model = quarter_car_model(
        M_S,
        M_U,
        NET,
        TYRE,
        installation_stiffness=k_i,
        digressive=DigressiveDamper(C_S, knee, c_high),
        static_load=1e6,
    )
    res = simulate(model, t, r, road_velocity=rd, outputs=["cpl", "strut_disp"])
    cpl_ref, strut_ref = _ivp_series(t, r, rd, k_i, C_S, knee, c_high)
    lin = simulate(model, t, r, road_velocity=rd, outputs=["cpl"], nonlinear=False)
    scale = np.max(np.abs(cpl_ref))
    err = np.max(np.abs(res["cpl"][:, 0] - cpl_ref)) / scale
    gap = np.max(np.abs(lin["cpl"][:, 0] - cpl_ref)) / scale
    s_err = np.max(np.abs(res["strut_disp"][:, 0] - strut_ref)) / np.max(np.abs(strut_ref))
    return err, gap, s_err


def test_digressive_behind_installation_spring_error_is_small():
    """The excess force reaches the terminals through k_i exactly (filter H = 1 - K_e / k_i);
    the law is evaluated on the unit rate without the unit motion its own force causes, an
    error of order |K_unit| / k_i that falls as 1/k_i (exact series model: law inside k_i)."""
    err, gap, s_err = _series_errors(2e6)
    # measured 3.6 % of the peak load and 1.3 % of the peak strut travel at k_i = 2 MN/m
    # (|K_unit(10 Hz)| / k_i ~ 5 %); the linear model misses the excess itself (~80 %)
    assert err < 0.06 and gap > 0.3 and s_err < 0.03, (err, gap, s_err)
    err10, _, _ = _series_errors(2e7)
    assert err10 < 0.25 * err, (err, err10)  # 1/k_i: ~10x smaller (time-step error floor ~1e-3)


def test_quarter_car_of_a_car_takes_its_share_of_the_submass():
    """quarter_car(car, corner): the corner's sprung share m_s = W/g - m_u carries the fraction
    m_s / M of the submass's mass, stiffness and damping (same frequency and damping ratio)."""
    car = CarParameters.load(THESIS_CAR)
    sub = SprungSubmass(20.0, 20.0 * (2 * np.pi * 9.0) ** 2, 200.0)
    from inerter.model.ride import quarter_car

    q = quarter_car(car.replace(sprung_submass=sub), "RL")
    c = car.corners["RL"]
    m_s = car.static_loads()[2] / G - c.unsprung_mass
    share = m_s / car.sprung_mass
    assert q.coords == ("body", "unsprung", "submass")
    assert q.M[0, 0, 0] == pytest.approx(m_s - share * 20.0, rel=1e-12)
    assert q.M[0, 2, 2] == pytest.approx(share * 20.0, rel=1e-12)
    k_sub = q.elements[-1].spec.values["k_submass"][0]
    assert np.sqrt(k_sub / q.M[0, 2, 2]) / (2 * np.pi) == pytest.approx(9.0, rel=1e-12)
