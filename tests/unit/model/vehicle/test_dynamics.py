"""9-DOF single-track dynamics: equilibrium, vertical modes vs an independent 4-DOF model,
inerter mass matrix, network residualisation, RK4 convergence order."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from inerter.model.vehicle.dynamics import (
    IDX,
    AxleSuspension,
    Chassis,
    G,
    SingleTrackModel,
    combine_corners,
    residualise,
    rk4_step,
    stability_step,
    static_state,
)


class SimpleParts:
    """A small car for the tests: magic-formula tyre, optional constant aero, power-limited engine."""

    def __init__(self, cl_a: float = 0.0, cd_a: float = 0.0, mu: float = 1.5):
        self.cl_a, self.cd_a, self.mu = cl_a, cd_a, mu

    def tyre_forces(self, axle, kappa, alpha, fz):
        fx0 = self.mu * fz * ca.sin(1.6 * ca.atan(12.0 * kappa))
        fy0 = self.mu * fz * ca.sin(1.4 * ca.atan(10.0 * alpha))
        return ca.cos(ca.atan(8 * alpha)) * fx0, ca.cos(ca.atan(8 * kappa)) * fy0

    def relaxation_lengths(self, axle, fz):
        return 0.15 + 0.0 * fz, 0.3 + 0.0 * fz

    def aero(self, h_f, h_r, speed):
        q = 0.5 * 1.225 * speed * speed
        return q * self.cd_a, 0.45 * q * self.cl_a, 0.55 * q * self.cl_a

    def drive_torque(self, throttle, omega_r, speed):
        return throttle * ca.fmin(300e3 / ca.fmax(speed, 5.0), 6000.0) * 0.33

    def brake_torques(self, brake):
        return 0.6 * 5000 * brake, 0.4 * 5000 * brake

    def rolling_resistance(self, fz_total, speed):
        return 0.0 * fz_total


CH = Chassis(m_s=500.0, m_uf=40.0, m_ur=44.0, i_yy=700.0, i_zz=800.0, a=1.5, b=1.3, h_cog=0.3,
             r_wf=0.33, r_wr=0.33, j_wf=1.6, j_wr=2.0, ride_height_f=0.03, ride_height_r=0.05)
K_S = (70e3, 80e3)      # axle wheel rates [N/m]
K_T = (500e3, 520e3)    # axle tyre rates [N/m]


def spring_axle(k, kt, c=0.0, b=0.0):
    """parallel(k, c, b) at the wheel: one spring state (force), D = c, b_direct = b."""
    return AxleSuspension(A=np.zeros((1, 1)), B=np.array([k]), C=np.ones(1), D=c, b_direct=b,
                          tyre_force=lambda x, v: kt * x)


def vertical_jacobian(model, speed=20.0):
    x = ca.SX.sym("x", model.n_states)
    xdot, _ = model.time_derivative(x, 0.0, 0.0, ca.DM.zeros(5))
    return np.asarray(ca.Function("j", [x], [ca.jacobian(xdot, x)])(static_state(model, speed)))


def test_static_state_is_an_equilibrium_without_aero():
    model = SingleTrackModel(CH, spring_axle(K_S[0], K_T[0]), spring_axle(K_S[1], K_T[1]), SimpleParts())
    x = ca.SX.sym("x", model.n_states)
    xdot, out = model.time_derivative(x, 0.0, 0.0, ca.DM.zeros(5))
    f = ca.Function("f", [x], [xdot, out["fz_f"], out["fz_r"]])
    xd, fzf, fzr = (np.asarray(v).ravel() for v in f(static_state(model, 1e-3 + 10.0)))
    vertical = [IDX[k] for k in ("q", "w", "w_uf", "w_ur", "z_s", "phi", "z_uf", "z_ur")]
    assert np.max(np.abs(xd[vertical])) < 1e-9
    # static tyre loads add up to the weight (lift-off smoothing only acts below 50 N: exact)
    assert float(fzf[0] + fzr[0]) == pytest.approx(CH.m_total * G, rel=1e-12)
    assert float(fzf[0]) / float(fzf[0] + fzr[0]) == pytest.approx(
        (CH.m_s * CH.b / CH.wheelbase + CH.m_uf) / CH.m_total, rel=1e-12)


def _independent_modes(bf=0.0, br=0.0):
    """Undamped 4-DOF heave/pitch/wheel-hop model written independently (q = z_s, phi, z_uf, z_ur)."""
    a, b = CH.a, CH.b
    # suspension travel of axle i: d_i = z_ui - z_s + s_i phi with s_f = a, s_r = -b
    Tf = np.array([-1.0, a, 1.0, 0.0])
    Tr = np.array([-1.0, -b, 0.0, 1.0])
    K = K_S[0] * np.outer(Tf, Tf) + K_S[1] * np.outer(Tr, Tr)
    K[2, 2] += K_T[0]
    K[3, 3] += K_T[1]
    M = np.diag([CH.m_s, CH.i_yy, CH.m_uf, CH.m_ur]) + bf * np.outer(Tf, Tf) + br * np.outer(Tr, Tr)
    w2 = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(w2)) / (2 * np.pi)


def _model_modes(model):
    J = vertical_jacobian(model)
    idx = [IDX[k] for k in ("phi", "q", "z_s", "w", "z_uf", "w_uf", "z_ur", "w_ur")]
    idx += list(range(len(IDX), model.n_states))  # spring states
    ev = np.linalg.eigvals(J[np.ix_(idx, idx)])
    f = np.abs(ev[np.abs(ev.imag) > 1e-6]) / (2 * np.pi)
    return np.sort(np.unique(np.round(f, 9)))


@pytest.mark.parametrize("inertance", [0.0, 60.0])
def test_vertical_modes_match_an_independent_four_dof_model(inertance):
    # No damping, no tyre-slip coupling in the vertical block: the eigenfrequencies are those of
    # M q'' + K q = 0; an inerter across the terminals adds b T T^T to M.  The two spring-force
    # states duplicate the suspension travels: two extra zero modes, the same 4 frequencies.
    model = SingleTrackModel(CH, spring_axle(K_S[0], K_T[0], b=inertance),
                             spring_axle(K_S[1], K_T[1], b=inertance), SimpleParts())
    expected = _independent_modes(inertance, inertance)
    got = _model_modes(model)
    assert len(got) == 4
    np.testing.assert_allclose(got, expected, rtol=1e-6)   # same linear algebra: round-off only
    assert 1.0 < expected[0] < 4.0 and 10.0 < expected[-1] < 25.0   # body and hub modes (fig. 6-33)


def test_inerter_lowers_the_body_modes():
    plain = _model_modes(SingleTrackModel(CH, spring_axle(*K_S[:1], K_T[0]),
                                          spring_axle(K_S[1], K_T[1]), SimpleParts()))
    heavy = _model_modes(SingleTrackModel(CH, spring_axle(K_S[0], K_T[0], b=80.0),
                                          spring_axle(K_S[1], K_T[1], b=80.0), SimpleParts()))
    assert heavy[0] < plain[0]


def _admittance(A, B, C, D, s):
    n = A.shape[0]
    return np.array([C @ np.linalg.solve(si * np.eye(n) - A, B) + D for si in s])


def test_residualise_keeps_the_ride_band_and_drops_fast_modes():
    from inerter.model.networks import parse_network, realise
    # an installation spring in series with a damper and a spring: k/c = 2.45e6/500 = 4900 1/s
    net = parse_network("series(k_i, parallel(k_s, c_s))")
    ss = realise(net, {"k_i": 2.45e6, "k_s": 76e3, "c_s": 500.0})
    A, B, C, D, _ = combine_corners([ss])
    Ar, Br, Cr, Dr = residualise(A, B, C, D, 2513.0)
    assert Ar.shape[0] == A.shape[0] - 1
    assert np.all(np.abs(np.linalg.eigvals(Ar)) <= 2513.0)
    s = 2j * np.pi * np.array([0.01, 1.0, 3.0, 15.0, 40.0])
    full, red = _admittance(A, B, C, D, s), _admittance(Ar, Br, Cr, Dr, s)
    rel = np.abs(red - full) / np.abs(full)
    # error ~ omega / lambda: 251 / 4900 = 5 % at 40 Hz; below 1 % up to 15 Hz
    assert rel[-1] < 0.06 and np.all(rel[:-1] < 0.02) and rel[0] < 1e-6


def test_rk4_converges_at_fourth_order():
    # the closed car on a constant-radius arc with a smooth road: error of the end state at
    # steps h, h/2, h/4 against h/32; RK4's ratio per halving is 16 (order 4)
    model = SingleTrackModel(CH, spring_axle(K_S[0], K_T[0], c=3000.0), spring_axle(K_S[1], K_T[1], c=3000.0),
                             SimpleParts(cl_a=3.0, cd_a=1.0))
    x = ca.SX.sym("x", model.n_states)
    s = ca.SX.sym("s")
    road = 0.004 * ca.sin(2 * np.pi * s / 7.0)
    slope = ca.jacobian(road, s)
    inp = ca.vertcat(1.0 / 150.0, road, slope, 0.6 * road, 0.6 * slope)
    dxds, _ = model.space_derivative(x, 0.03 + 0.01 * ca.sin(s / 5.0), 0.3, inp)
    f = ca.Function("f", [x, s], [dxds])
    h = ca.SX.sym("h")
    step = ca.Function("step", [x, s, h], [rk4_step(lambda xx, ss: f(xx, ss), x, (s, s + h / 2, s + h), h)])

    def run(hh, length=6.0):
        xx = static_state(model, 30.0)
        n = int(round(length / hh))
        for k in range(n):
            xx = step(xx, k * hh, hh)
        return np.asarray(xx).ravel()

    ref = run(0.2 / 32)
    errs = [np.linalg.norm((run(hh) - ref) / (np.abs(ref) + 1.0)) for hh in (0.2, 0.1, 0.05)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 3.5) & (orders < 4.6)), orders


def test_stability_step_follows_the_fastest_mode():
    model = SingleTrackModel(CH, spring_axle(K_S[0], K_T[0], c=3000.0), spring_axle(K_S[1], K_T[1], c=3000.0),
                             SimpleParts())
    ds = stability_step(model, [10.0, 40.0])
    J = vertical_jacobian(model, 10.0)
    lam = np.abs(np.linalg.eigvals(J)).max()
    assert ds[0] == pytest.approx(0.8 * 2.78 * 10.0 / lam, rel=1e-9)
    assert np.all(ds > 0)


def test_time_per_distance_never_runs_backwards():
    from inerter.model.vehicle.dynamics import MIN_PATH_FACTOR
    model = SingleTrackModel(CH, spring_axle(K_S[0], K_T[0]), spring_axle(K_S[1], K_T[1]), SimpleParts())
    x = np.array(static_state(model, 20.0), float)
    kappa = 0.05                                          # a 20 m radius corner, turning left
    for n, expected in ((0.0, 1.0 / 20.0), (-5.0, 1.25 / 20.0), (5.0, 0.75 / 20.0)):
        x[IDX["n"]] = n                                   # eq. (6.23): (1 - n kappa) / u
        assert float(model.time_per_distance(ca.DM(x), kappa)) == pytest.approx(expected, rel=1e-12)
    # 30 m to the inside, past the centre of curvature: (1 - n kappa) = -0.5 would make the lap's
    # time run backwards; the guard keeps it positive (only far off any track: 1 - w/R > 0 inside)
    x[IDX["n"]] = 30.0
    assert float(model.time_per_distance(ca.DM(x), kappa)) == pytest.approx(MIN_PATH_FACTOR / 20.0)
