"""Truth model of the virtual rig against closed forms and its own linear FRF.

Tolerances: the exact (matrix-exponential) discretisation with the input held at the step
midpoint is second-order accurate; at 2 kHz and <= 12 Hz the phase error is ~(w dt)^2/24 <
1e-4, and after 4 s of a 5 s run the start transient (damping ratio >= 0.3) is below 1e-4,
so steady-state amplitudes agree to 0.2 %.
"""

import numpy as np
import pytest

from inerter.model.networks import layout_expression, parse_network
from inerter.model.tyres.vertical import make_vertical_tyre
from inerter.rig.virtual_model import TruthCar, assemble, simulate

KT, CT = 250000.0, 300.0


def _car(a=0.78, b=0.78, ms=250.0, jp=None, jr=None, tf=1.3, tr=1.3):
    tyre = make_vertical_tyre("linear", {"k_t": KT, "c_t": CT})
    return TruthCar(
        ms,
        jp if jp is not None else ms * a * b,
        jr if jr is not None else ms * (tf / 2) ** 2,
        a,
        b,
        tf,
        tr,
        [tyre] * 4,
    )


def _sine(f, amp, sign=(1, 1, 1, 1)):
    w = 2 * np.pi * f
    s = np.asarray(sign, float)[None, None, :]

    def road(t):
        t = np.asarray(t)[None, :, None]
        return amp * np.sin(w * t) * s, amp * w * np.cos(w * t) * s, -amp * w * w * np.sin(w * t) * s

    return road


def _phasor(y, t, f):
    sel = t > 4.0
    return 2 * np.mean(y[sel] * np.exp(-2j * np.pi * f * t[sel]))


def _values(d):
    return [{k: np.array([v]) for k, v in d.items()}] * 4


def test_decoupled_heave_equals_quarter_car_closed_form_with_inerter():
    # J_p = m a b and J_r = m (t/2)^2 decouple the corners: each is a quarter car of m_s/4
    # on parallel(k_s, c_s, b_s) (type 1: inerter across the terminals -> b_direct path)
    vals = dict(k_s=38000.0, c_s=1200.0, b_s=10.0)
    net = parse_network(layout_expression("type1"))
    mu = np.array([[14.0, 14.0, 14.0, 14.0]])
    f, amp = 6.0, 2e-3
    out = simulate(_car(), [net] * 4, _values(vals), mu, _sine(f, amp), 5.0, 2000.0)
    w = 2 * np.pi * f
    s = 1j * w
    ms, m = 250.0 / 4, 14.0
    ys = vals["k_s"] + vals["c_s"] * s + vals["b_s"] * s**2  # suspension impedance x s
    yt = KT + CT * s
    # [ms s^2 + ys, -ys; -ys, m s^2 + ys + yt] [xs; xu] = [0; yt r]
    M = np.array([[ms * s**2 + ys, -ys], [-ys, m * s**2 + ys + yt]])
    xs, xu = np.linalg.solve(M, np.array([0.0, yt * amp]))
    # phasors of sin inputs: the simulated response to amp sin(wt) is Im(X e^{jwt}) -> -j X
    for name, ref in (("body_acc", -(w**2) * xs), ("hub_acc", -(w**2) * xu)):
        got = _phasor(out[name][0, :, 0], out["t"], f)
        assert got == pytest.approx(-1j * ref, rel=2e-3)
    F = _phasor(out["susp_force"][0, :, 0], out["t"], f)
    assert F == pytest.approx(-1j * ys * (xu - xs), rel=2e-3)


def test_type2_pitch_run_matches_assembled_linear_frf():
    vals = dict(k_s=38000, c_s=1200, b_s=8.6, k_m=225000, k_m2=187000, c_m2=380, c_m3=300, k_i=1225e3)
    net = parse_network(layout_expression("type2"))
    car = _car(a=0.77, b=0.795, jp=30.5, jr=28.0, tf=1.32, tr=1.21)
    mu = np.array([[14.0, 14.0, 15.0, 15.0]])
    f, amp, sign = 11.0, 1e-3, (1, 1, -1, -1)
    out = simulate(car, [net] * 4, _values(vals), mu, _sine(f, amp, sign), 5.0, 2000.0)
    asm = assemble(car, [net] * 4, _values(vals), mu)
    w = 2 * np.pi * f
    u = np.concatenate([amp * np.array(sign), 1j * w * amp * np.array(sign)]).astype(complex)
    X = np.linalg.solve(1j * w * np.eye(asm.A.shape[1]) - asm.A[0], asm.Bu[0] @ u)
    hub = -(w**2) * X[3:7]
    for i in range(4):
        assert _phasor(out["hub_acc"][0, :, i], out["t"], f) == pytest.approx(-1j * hub[i], rel=2e-3)


def test_tyre_cannot_pull_and_static_load_balances_weight():
    net = parse_network("parallel(k_s, c_s)")
    car = _car()
    mu = np.array([[14.0] * 4])
    W = car.static_loads(mu[0])
    assert W.sum() == pytest.approx((250 + 56) * 9.80665)
    out = simulate(
        car, [net] * 4, _values({"k_s": 38000.0, "c_s": 300.0}), mu, _sine(17.0, 8e-3), 2.0, 2000.0
    )
    pad = out["pad_load"][0]
    assert pad.min() >= 0.0 and np.any(pad == 0.0)  # lifted off, never negative


def test_vectorised_tyre_equals_per_corner_tyres():
    from inerter.model.tyres.vertical import tyre_preset
    from inerter.rig.virtual_model import _vectorised

    tyres = [tyre_preset("thesis-table-5-8-front")] * 2 + [tyre_preset("thesis-table-5-8-rear")] * 2
    rng = np.random.default_rng(0)
    d, v = rng.normal(0, 2e-3, (3, 4)), rng.normal(0, 0.1, (3, 4))
    ref = np.stack([tyres[i].force(d[:, i], v[:, i]) for i in range(4)], axis=1)
    assert np.array_equal(_vectorised(tyres).force(d, v), ref)
    assert _vectorised([tyres[0], make_vertical_tyre("linear", {"k_t": 1.0, "c_t": 1.0})] * 2) is None


def test_static_loads_balance_forces_and_moments_with_an_offset_submass():
    car = _car(a=0.7, b=0.9, tf=1.3, tr=1.2)
    car.submass = {"mass": 40.0, "stiffness": 1e5, "damping": 500.0, "x": 0.3, "y": 0.2}
    W = car.static_loads(np.zeros(4), g=1.0)
    l, y = car.lever()
    assert W.sum() == pytest.approx(290.0)
    assert W @ l == pytest.approx(40.0 * 0.3)  # pitch moment about the CoG
    assert W @ y == pytest.approx(40.0 * 0.2)  # roll moment
