"""Ride-model FRFs against closed forms, a Lyapunov solution and model reductions.

Tolerances: the FRF is exact linear algebra, so comparisons with closed forms and between
independent routes (second-order solve vs first-order state space) use 1e-9 relative
(rounding only, conditioning of the 34-state full car).  The Lyapunov/FRF-integral check
is limited by the trapezoid quadrature of the integral (~1e-5 on 8000 log-spaced points;
1e-3 used).
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from inerter.errors import InputError
from inerter.model.ride import frequency_response, full_car, half_car, quarter_car, quarter_car_model
from inerter.model.ride.model import RideModel, Station, TyreLink
from inerter.model.ride.statespace import state_space, state_space_frf
from inerter.model.tyres import make_vertical_tyre
from inerter.parameters import Axle, CarParameters, NetworkSpec, TyreSpec

ROOT = Path(__file__).resolve().parents[4]
THESIS_CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"
F = np.geomspace(0.2, 60, 80)
TIGHT = 1e-9


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def car():
    return CarParameters.load(THESIS_CAR)


def _linear_tyres(car, k=250e3, c=300.0):
    tyre = TyreSpec("linear", {"k_t": k, "c_t": c})
    return car.replace(corners={n: dataclasses.replace(cn, tyre=tyre) for n, cn in car.corners.items()})


def test_sdof_transmissibility_closed_form():
    # one mass on a linear spring-damper to the post: T = (k + jwc) / (k - w^2 m + jwc)
    m, k, c = 65.0, 38e3, 1200.0
    tyre = make_vertical_tyre("linear", {"k_t": k, "c_t": c})
    st = Station("body", 0, np.array([[1.0]]), [], [0], np.array([m]), 0, "")
    model = RideModel(
        "quarter",
        ("body",),
        np.array([[[m]]]),
        [],
        [TyreLink("s", 0, 0, tyre, 1.0, np.array([m * 9.81]))],
        [st],
        ("post",),
        None,
    )
    r = frequency_response(model, F, outputs=["hub_acc", "cpl"])
    w = 2 * np.pi * F
    T = (k + 1j * w * c) / (k - w**2 * m + 1j * w * c)
    assert _rel(r["hub_acc"][:, 0, 0], -(w**2) * T) < TIGHT
    assert _rel(r["cpl"][:, 0, 0], (k + 1j * w * c) * (1 - T)) < TIGHT


@pytest.mark.parametrize("k_inst", [None, 650e3])
def test_quarter_car_closed_form(k_inst):
    ms, mu, ks, cs, kt, ct, ir = 65.0, 15.0, 38e3, 1200.0, 250e3, 100.0, 1.6
    net = NetworkSpec("parallel(k_s, c_s)", {"k_s": ks, "c_s": cs})
    model = quarter_car_model(
        ms,
        mu,
        net,
        TyreSpec("linear", {"k_t": kt, "c_t": ct}),
        installation_ratio=ir,
        installation_stiffness=k_inst,
    )
    r = frequency_response(model, F)
    w = 2 * np.pi * F
    Kn = ks + 1j * w * cs
    Ks = Kn if k_inst is None else 1 / (1 / Kn + 1 / k_inst)  # series installation spring
    Kt = kt + 1j * w * ct
    # m_s: -w^2 ms zs = Ks (zu - zs);  m_u: -w^2 mu zu = -Ks (zu - zs) + Kt (r - zu)
    zu = Kt / (-(w**2) * mu + Ks + Kt - Ks**2 / (Ks - w**2 * ms))
    zs = Ks * zu / (Ks - w**2 * ms)
    F_s = Ks * (zu - zs)
    assert _rel(r["body_acc"][:, 0, 0], -(w**2) * zs) < TIGHT
    assert _rel(r["hub_acc"][:, 0, 0], -(w**2) * zu) < TIGHT
    assert _rel(r["cpl"][:, 0, 0], Kt * (1 - zu)) < TIGHT
    assert _rel(r["susp_force"][:, 0, 0], F_s) < TIGHT
    # strut: (wheel travel - installation deflection) / IR; rigid installation -> travel / IR
    strut = ((zu - zs) - (0 if k_inst is None else F_s / k_inst)) / ir
    assert _rel(r["strut_disp"][:, 0, 0], strut) < TIGHT
    assert _rel(r["wheel_travel"][:, 0, 0], zu - zs) < TIGHT
    # eq. (4.13) and (4.16): the dynamic stiffnesses are the suspension's and the tyre's
    assert _rel(r["susp_dynamic_stiffness"][:, 0, 0], Ks) < TIGHT
    assert _rel(r["tyre_dynamic_stiffness"][:, 0, 0], Kt) < TIGHT
    with pytest.raises(InputError, match="not defined"):
        frequency_response(model, F, outputs=["apparent_mass"])


def test_quarter_car_white_road_velocity_lyapunov_vs_frf_integral():
    # road velocity white with two-sided intensity W: state-space covariance (Lyapunov) against
    # (1/pi) int_0^inf |H_r(jw) / (jw)|^2 W dw.  No tyre damping, so no output feeds through w.
    net = NetworkSpec(
        "series(k_m, parallel(k_s, c_s, b_s))", {"k_m": 300e3, "k_s": 38e3, "c_s": 1200.0, "b_s": 8.6}
    )
    model = quarter_car_model(65.0, 15.0, net, TyreSpec("linear", {"k_t": 250e3, "c_t": 0.0}))
    sys = state_space(model)
    nr, W = sys.n_r, 1e-4
    # X = X_e + T r (rigid translation of every coordinate): A T + B_r = 0, so X_e' = A X_e + (B_r' - T) w
    T = np.zeros(sys.n)
    T[: model.n_q] = 1.0
    A = sys.A[0]
    assert np.allclose(A @ T, -sys.Bu[0, :, 0], atol=1e-6 * np.abs(sys.Bu).max())
    Be = sys.Bu[0, :, nr] - T
    # spring-force states duplicate coordinate information (invariants with eigenvalue 0,
    # uncontrollable): restrict to the controllable subspace (Arnoldi basis) first
    Q = _controllable_basis(A, Be)
    Ar, Br = Q.T @ A @ Q, Q.T @ Be
    assert np.all(np.linalg.eigvals(Ar).real < 0)
    P = scipy.linalg.solve_continuous_lyapunov(Ar, -W * np.outer(Br, Br))
    names = ["body_acc", "cpl", "wheel_travel"]
    S, blocks = model.output_matrix(names)
    C = (S @ sys.Cs)[0] @ Q
    var_lyap = np.einsum("oi,ij,oj->o", C, P, C)
    f = np.geomspace(1e-3, 1e6, 8000)  # CPL tail ~ W k_t^2 / (pi w_max): 6e-6 relative at 1 MHz
    r = frequency_response(model, f, outputs=names)
    w = 2 * np.pi * f
    for i, name in enumerate(names):
        H = r[name][:, 0, 0] / (1j * w)
        var_frf = np.trapezoid(np.abs(H) ** 2 * W, w) / np.pi
        assert var_frf == pytest.approx(var_lyap[i], rel=1e-3), name


def _controllable_basis(A, b, rtol=1e-10):
    """Orthonormal basis of the Krylov space of (A, b) by Arnoldi with re-orthogonalisation."""
    V = [b / np.linalg.norm(b)]
    for _ in range(A.shape[0] - 1):
        w = A @ V[-1]
        norm0 = np.linalg.norm(w)
        for _ in range(2):
            w = w - np.stack(V, 1) @ (np.stack(V, 1).T @ w)
        if np.linalg.norm(w) <= rtol * norm0:
            break
        V.append(w / np.linalg.norm(w))
    return np.stack(V, 1)


def test_second_order_and_state_space_routes_agree(car):
    # asymmetric corner, heave element, anti-roll bar, strut frame: both routes exact
    fl = car.corners["FL"]
    car2 = car.replace(
        corners={**car.corners, "FL": dataclasses.replace(fl, unsprung_mass=16.0)},
        axles={
            "front": Axle(NetworkSpec("parallel(k_h, c_h)", {"k_h": 1e5, "c_h": 800.0}), 1.2, 15e3),
            "rear": Axle(None, 1.0, 8e3),
        },
        network_frame="strut",
    )
    for model in (full_car(car2), half_car(car2), quarter_car(car2, "RR")):
        names = model.available_outputs()
        r = frequency_response(model, F, outputs=names)
        out, blocks = state_space_frf(model, F, names, np.eye(len(model.inputs)))
        for name in names:
            assert _rel(out[0][:, blocks[name][0]], r[name]) < TIGHT, (model.kind, name)


def test_half_car_decouples_into_quarter_cars(car):
    # pitch inertia M a b: the body acts as two masses M b/l (front) and M a/l (rear) -> two quarter cars
    car = car.replace(pitch_inertia=car.sprung_mass * car.a * car.b)
    half = frequency_response(half_car(car), F, outputs=["body_acc", "cpl", "strut_disp", "susp_force"])
    for k, corner in enumerate(("FL", "RL")):
        q = frequency_response(
            quarter_car(car, corner), F, outputs=["body_acc", "cpl", "strut_disp", "susp_force"]
        )
        assert _rel(half["body_acc"][:, k, k], q["body_acc"][:, 0, 0]) < TIGHT
        assert _rel(half["strut_disp"][:, k, k], q["strut_disp"][:, 0, 0]) < TIGHT
        assert _rel(half["cpl"][:, k, k], 2 * q["cpl"][:, 0, 0]) < TIGHT  # axle = two corners
        assert _rel(half["susp_force"][:, k, k], 2 * q["susp_force"][:, 0, 0]) < TIGHT
        assert np.max(np.abs(half["cpl"][:, 1 - k, k])) < 1e-9 * np.max(np.abs(half["cpl"][:, k, k]))


def test_full_car_reduces_to_half_car_with_symmetric_inputs(car):
    car = car.replace(
        axles={
            "front": Axle(NetworkSpec("parallel(k_h, c_h)", {"k_h": 1e5, "c_h": 800.0}), 1.0, 20e3),
            "rear": Axle(None, 1.0, 10e3),
        }
    )  # the anti-roll bars must not matter
    names = [
        "body_acc",
        "hub_acc",
        "cpl",
        "strut_disp",
        "susp_force",
        "ride_height",
        "pitch_acc",
        "wdist",
        "apparent_mass",
    ]
    for mode in ("heave", "pitch"):
        full = frequency_response(full_car(car), F, outputs=names, inputs=mode)
        half = frequency_response(half_car(car), F, outputs=names, inputs=mode)
        for name in ("body_acc", "hub_acc", "strut_disp"):
            assert _rel(full[name][:, ::2], half[name]) < TIGHT, name  # FL, RL vs front, rear
        for name in ("cpl", "susp_force"):
            assert _rel(full[name][:, 0::2] + full[name][:, 1::2], half[name]) < TIGHT, name
        for name in ("ride_height", "pitch_acc", "wdist", "apparent_mass"):
            assert _rel(full[name], half[name]) < TIGHT, name
        assert np.max(np.abs(full["roll_acc"] if "roll_acc" in full.data else 0)) == 0


def test_strut_frame_equals_wheel_frame_scaled(car):
    # values on the damper line times IR^2 are the wheel-frame values (admittance homogeneous)
    corners = {}
    for n, c in car.corners.items():
        ir2 = c.installation_ratio**2
        corners[n] = dataclasses.replace(c, network=c.network.scaled(ir2))
    strut = car.replace(corners=corners, network_frame="strut")
    a = frequency_response(full_car(car), F, outputs=["cpl", "strut_disp"])
    b = frequency_response(full_car(strut), F, outputs=["cpl", "strut_disp"])
    assert _rel(b["cpl"], a["cpl"]) < TIGHT and _rel(b["strut_disp"], a["strut_disp"]) < TIGHT


def test_apparent_mass_tends_to_axle_sprung_mass(car):
    # eq. (5.1) in quasi-static heave: the axle carries M b / l (front) and M a / l (rear)
    r = frequency_response(half_car(car), [0.01], outputs=["apparent_mass"], inputs="heave")
    M, l = car.sprung_mass, car.wheelbase
    np.testing.assert_allclose(r["apparent_mass"][0, :, 0].real, [M * car.b / l, M * car.a / l], rtol=1e-3)


def test_weight_distribution_is_linearised_eq_4_23(car):
    r = frequency_response(half_car(car), F, outputs=["cpl", "wdist"], inputs="pitch")
    W = half_car(car).static_axle_loads()
    WF, WR = W["front"][0], W["rear"][0]
    expect = 100 * (r["cpl"][:, 0, 0] * WR - r["cpl"][:, 1, 0] * WF) / (WF + WR) ** 2
    assert _rel(r["wdist"][:, 0, 0], expect) < TIGHT


def test_batch_equals_single_designs(car):
    cs = np.array([700.0, 1500.0, 3500.0])
    bs = np.array([0.0, 10.0, 56.5])
    batch = car.with_network_values(c_s=cs, b_s=bs)
    rb = frequency_response(half_car(batch), F, outputs=["cpl", "ride_height"], inputs="heave")
    assert rb["cpl"].shape == (3, F.size, 2, 1)
    for i in range(3):
        ri = frequency_response(
            half_car(car.with_network_values(c_s=cs[i], b_s=bs[i])),
            F,
            outputs=["cpl", "ride_height"],
            inputs="heave",
        )
        assert _rel(rb["cpl"][i], ri["cpl"]) < TIGHT and _rel(rb["ride_height"][i], ri["ride_height"]) < TIGHT


def test_linear_tyre_car_and_inerter_free_network(car):
    # zero inertance and inerter friction disconnect the inerter branch of type 2: the
    # conventional suspension (network without that branch)
    lin = _linear_tyres(car)
    zero = lin.with_network_values(b_s=0.0, c_m3=0.0)
    no_inerter = {
        n: dataclasses.replace(
            c,
            network=NetworkSpec(
                "parallel(k_s, series(c_s, k_m))", {k: c.network.values[k] for k in ("k_s", "c_s", "k_m")}
            ),
        )
        for n, c in lin.corners.items()
    }
    a = frequency_response(half_car(zero), F, outputs=["cpl"])
    b = frequency_response(half_car(lin.replace(corners=no_inerter)), F, outputs=["cpl"])
    assert _rel(a["cpl"], b["cpl"]) < TIGHT


def test_bad_requests_raise_input_error(car):
    model = half_car(car)
    with pytest.raises(InputError, match="unknown ride output"):
        frequency_response(model, F, outputs=["nope"])
    with pytest.raises(InputError, match="not defined"):
        frequency_response(model, F, outputs=["roll_acc"])
    with pytest.raises(InputError, match="frequencies"):
        frequency_response(model, [0.0, 1.0])
    with pytest.raises(InputError, match="input mode"):
        frequency_response(model, F, inputs="warp")


def test_thesis_car_ride_frequencies_and_damping(car):
    # section 5.5.1: springs set for ride frequencies "around 4 and 3.7 Hz" (front, rear) and
    # dampers for "a damping ratio of about 0.45"; conventional corner (no inerter), spring in
    # series with the linearised tyre on the corner's sprung mass.  "Around"/"about": 10% and
    # 0.3..0.5 accepted (the thesis numbers are design targets, Table 5-11 the estimates).
    for corner, f_target in (("FL", 4.0), ("RL", 3.7)):
        c = car.corners[corner]
        m_s = car.static_loads()[CORNERS_INDEX[corner]] / 9.80665 - c.unsprung_mass
        k_t = c.tyre.make().linearised()[0]
        k_s = c.network.values["k_s"]
        k_ride = 1 / (1 / k_s + 1 / k_t + 1 / c.installation_stiffness)
        f_ride = np.sqrt(k_ride / m_s) / (2 * np.pi)
        assert f_ride == pytest.approx(f_target, rel=0.1), corner
        zeta = c.network.values["c_s"] / (2 * np.sqrt(k_s * m_s))
        assert 0.3 < zeta < 0.5, corner


CORNERS_INDEX = {"FL": 0, "FR": 1, "RL": 2, "RR": 3}


def test_installation_stiffness_study_table_5_4():
    # Table 5-4 quarter car (65 kg, 15 kg, 38 N/mm, damping ratio 0.4, tyre 250 N/mm and
    # 0.1 N/mm/s) with k_i = 100, 200, 650 N/mm (figures 5-15..5-18): a softer installation
    # lowers the body-mode frequency and leaves the hub mode less controlled (higher CPL peak).
    ms, mu, ks = 65.0, 15.0, 38e3
    cs = 0.4 * 2 * np.sqrt(ks * ms)
    f = np.linspace(0.5, 40, 2000)
    peaks, body_f = [], []
    for k_i in (100e3, 200e3, 650e3):
        model = quarter_car_model(
            ms,
            mu,
            NetworkSpec("parallel(k_s, c_s)", {"k_s": ks, "c_s": cs}),
            TyreSpec("linear", {"k_t": 250e3, "c_t": 100.0}),
            installation_stiffness=k_i,
        )
        r = frequency_response(model, f, outputs=["cpl", "body_acc"])
        hub = f > 8
        peaks.append(np.abs(r["cpl"][hub, 0, 0]).max())
        body = np.abs(r["body_acc"][:, 0, 0] / (-((2 * np.pi * f) ** 2)))  # body / input displacement
        body_f.append(f[np.argmax(body)])
    assert peaks[0] > peaks[1] > peaks[2]
    assert body_f[0] <= body_f[1] <= body_f[2]


def test_inertance_setups_1_to_5_lower_body_and_hub_modes(car):
    # Tables 5-11..5-15 (front, rear inertance); section 5.5.1 "Discussion of results": more
    # inertance -> larger effective sprung mass -> lower body-mode frequency and amplitude, and
    # a hub mode whose frequency "decreases dramatically".  Qualitative (figures are missing):
    # strict monotonicity over the five setups.
    b_front, b_rear = [8.6, 10.5, 16.5, 20.8, 30.0], [11.5, 22.5, 31.5, 40.5, 56.5]
    f = np.linspace(0.5, 40, 4000)
    w = 2 * np.pi * f
    body_f, body_amp, hub_f = [], [], []
    for bf, br in zip(b_front, b_rear, strict=True):
        c = car.with_network_values("front", b_s=bf).with_network_values("rear", b_s=br)
        r = frequency_response(half_car(c), f, outputs=["body_acc", "cpl"], inputs="heave")
        body = np.abs(r["body_acc"][:, :, 0]) / w[:, None] ** 2  # body / post displacement
        low, high = f < 8, f > 6
        body_f.append(f[low][np.argmax(body[low], axis=0)])
        body_amp.append(body[low].max(axis=0))
        hub_f.append(f[high][np.argmax(np.abs(r["cpl"][high, 1, 0]))])  # rear CPL hub-mode peak
    assert np.all(np.diff(np.array(body_f), axis=0) < 0) and np.all(np.diff(np.array(body_amp), axis=0) < 0)
    assert np.all(np.diff(hub_f[1:]) < 0) and hub_f[-1] < 0.7 * hub_f[1]  # setup 1: no peak below 40 Hz


def test_body_point_acceleration_from_heave_pitch_roll(car):
    # rigid body: the acceleration above FL (x = a, y = t_f / 2) is heave + x pitch + y roll
    r = frequency_response(full_car(car), F, outputs=["body_acc", "heave_acc", "pitch_acc", "roll_acc"])
    point = r["heave_acc"][:, 0] + car.a * r["pitch_acc"][:, 0] + 0.5 * car.track_front * r["roll_acc"][:, 0]
    assert _rel(point, r["body_acc"][:, 0]) < TIGHT
