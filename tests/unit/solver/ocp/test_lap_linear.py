"""The lap model linearised at lap states: checked against the ride model's half car (an
independent implementation of the same suspension) and for the slip coupling it adds."""

from pathlib import Path

import numpy as np
import pytest

from inerter.model.vehicle.car import load_car
from inerter.model.vehicle.dynamics import IDX, static_state
from inerter.objectives.model import ride_frfs
from inerter.parameters.car import CarParameters
from inerter.solver.ocp.lap_linear import jacobian_function, kept_states, lap_load_frf, load_frf
from inerter.solver.ocp.mloa import MloaSettings, lap_model

ROOT = Path(__file__).resolve().parents[4]


@pytest.fixture(scope="module")
def lap():
    car = load_car(ROOT / "configs" / "cars" / "generic_formula.yaml")[0]
    ride = CarParameters.load(ROOT / "configs" / "cars" / "thesis_test_car.yaml")
    model = lap_model(car, ride, MloaSettings())
    return model, ride, jacobian_function(model)


def test_static_frf_is_the_ride_models_half_car(lap):
    model, ride, fun = lap
    f = np.linspace(2.0, 30.0, 57)
    v = 2.5
    wb = model.chassis.a + model.chassis.b
    jac = fun(static_state(model, v), 0.0, 0.0, np.zeros(5))
    r = ride_frfs(ride, 2 * np.pi * f)
    hff, hfr = (np.asarray(x).ravel() for x in r["cpl_front"])
    hrf, hrr = (np.asarray(x).ravel() for x in r["cpl_rear"])
    delay = np.exp(-2j * np.pi * f * wb / v)
    for vertical_only in (True, False):
        keep = kept_states(model, vertical_only)
        one = load_frf(jac, v, f, wb, keep, both_inputs=False)
        both = load_frf(jac, v, f, wb, keep, both_inputs=True)
        # 1 %: the lap model's exponential tyre takes |x| and |v| smoothed over 1e-5 m and
        # 1e-4 m/s (its derivatives must exist at zero), which makes its static tangent 0.6 %
        # softer and its damping 0.4 % lower than the ride model's exact law (measured: 0.1-0.3 %
        # in the FRF); the aero map's ride-height stiffness adds 0.3 % at 2 Hz at 2.5 m/s (it
        # grows as V^2; the ride model has no aero).  At static, with no slip, the planar states
        # do not move the loads, so the full and the vertical linearisation agree.
        np.testing.assert_allclose(one[:, 0], hff, rtol=0.01)
        np.testing.assert_allclose(one[:, 1], hrr, rtol=0.01)
        np.testing.assert_allclose(both[:, 0], hff + hfr * delay, rtol=0.01)
        np.testing.assert_allclose(both[:, 1], hrr + hrf / delay, rtol=0.01)


def test_longitudinal_slip_couples_the_loads_and_lowers_the_hub_peak(lap):
    model, _, fun = lap
    v = 40.0
    x = static_state(model, v)
    c = model.chassis
    for axle, r in (("f", c.r_wf), ("r", c.r_wr)):     # braking at -5 % slip on both axles
        x[IDX[f"omega_{axle}"]] = 0.95 * v / r
        x[IDX[f"kappa_{axle}"]] = -0.05
        # the tyres where a rough road works them: 10 mm deflection at 0.1 m/s (at rest their
        # damping, 4 kN s/m, ties the wheels to the road and no hub peak shows below 40 Hz)
        x[IDX[f"z_u{axle}"]], x[IDX[f"w_u{axle}"]] = -0.01, -0.1
    jac = fun(x, 0.0, -0.5, np.zeros(5))
    f = np.linspace(8.0, 40.0, 641)
    wb = c.a + c.b
    full = np.abs(load_frf(jac, v, f, wb, kept_states(model), both_inputs=False))
    vert = np.abs(load_frf(jac, v, f, wb, kept_states(model, True), both_inputs=False))
    # the vertical block alone is blind to the slip; the full car's longitudinal force follows
    # the load (dFx/dFz at -5 % slip), which pitches the body and spins the wheels: the peak of
    # the front load's response moves down (measured 14.75 -> 14.20 Hz; the grid is 0.05 Hz)
    assert f[np.argmax(full[:, 0])] < f[np.argmax(vert[:, 0])] - 0.3
    assert not np.allclose(full, vert, rtol=0.01)


def test_lap_frf_is_the_median_of_its_linearisations(lap):
    model, _, fun = lap
    names = model.state_names()
    xs = [static_state(model, 20.0), static_state(model, 40.0)]
    hist = {k: np.array([x[i] for x in xs]) for i, k in enumerate(names)}
    hist.update(t=np.array([0.0, 1.0]), steer=np.zeros(2), pedal=np.array([0.2, 0.5]),
                zr_f=np.zeros(2), dzr_f=np.zeros(2), zr_r=np.zeros(2), dzr_r=np.zeros(2))
    f = np.array([3.0, 12.0, 20.0])
    wb = model.chassis.a + model.chassis.b
    keep = kept_states(model)
    each = [np.abs(load_frf(fun(x, 0.0, p, np.zeros(5)), x[IDX["u"]], f, wb, keep))
            for x, p in zip(xs, (0.2, 0.5), strict=True)]
    np.testing.assert_allclose(lap_load_frf(model, hist, f), 0.5 * (each[0] + each[1]), rtol=1e-12)
    only_fast = lap_load_frf(model, hist, f, select=np.array([False, True]))
    np.testing.assert_allclose(only_fast, each[1], rtol=1e-12)
    # no node to linearise about: no FRF (NaN), as for a lap with no finite node
    assert np.all(np.isnan(lap_load_frf(model, hist, f, select=np.zeros(2, bool))))


def _static_hist(model, n, v=30.0, **road):
    x = static_state(model, v)
    hist = {k: np.full(n, x[i]) for i, k in enumerate(model.state_names())}
    hist.update(t=np.arange(n) / 200.0, steer=np.zeros(n), pedal=np.zeros(n),
                **{k: road.get(k, np.zeros(n)) for k in ("zr_f", "dzr_f", "zr_r", "dzr_r")})
    return hist


def test_load_modes_of_a_static_lap_are_the_ride_models_and_a_smooth_road_has_no_spectrum(lap):
    from inerter.solver.ocp.lap_linear import lap_load_modes

    model, ride, _ = lap
    hist = _static_hist(model, 3, v=2.5)
    hist["fz_f"] = hist["fz_r"] = np.zeros(3)
    modes = lap_load_modes(model, hist, samples=3)
    f = modes["freq_hz"]
    r = ride_frfs(ride, 2 * np.pi * f)
    own = np.abs(np.column_stack([np.asarray(r["cpl_front"][0]).ravel(),
                                  np.asarray(r["cpl_rear"][1]).ravel()]))
    # the vertical block against its own wheel's road is the ride model's half car (to 1 % from
    # 2 Hz, test_static_frf_is_the_ride_models_half_car; below, the aero map's ride-height
    # stiffness, which the ride model lacks, adds 1.3 % at 1 Hz); at rest the tyres' damping ties the wheels
    # to the road: the hub "peak" is a 4 % hump at 24.6 Hz and the body mode a shoulder, neither
    # a peak (NaN)
    np.testing.assert_allclose(modes["vertical"][f >= 2.0], own[f >= 2.0], rtol=0.01)
    lin = modes["peaks_hz"]["linearised"]
    assert np.all(np.isnan(lin["body"])) and np.all(np.isnan(lin["hub"]))
    assert modes["vertical"].shape == modes["full"].shape == (len(f), 2)
    assert all(np.isnan(modes["peaks_hz"]["spectrum"]["hub"]))      # no unevenness, no H1
    # worked as a rough road works them (10 mm, 0.1 m/s) the tyres let the hub mode show at
    # fig. 6-33's 15 Hz (the exponential tyre's tangent and damping at that deflection)
    for a in "fr":
        hist[f"z_u{a}"], hist[f"w_u{a}"] = hist[f"z_u{a}"] - 0.01, hist[f"w_u{a}"] - 0.1
    worked = lap_load_modes(model, hist, samples=3)["peaks_hz"]["linearised"]
    assert worked["hub"] == pytest.approx([15.0, 15.0], abs=0.5)


def test_load_modes_spectrum_finds_the_peaks_of_a_known_response(lap):
    from scipy.signal import freqs, lsim

    from inerter.solver.ocp.lap_linear import BODY_BAND, HUB_BAND, lap_load_modes

    model, _, _ = lap
    n = 200 * 120                                     # 120 s at 200 Hz
    z = np.random.default_rng(3).normal(0.0, 1e-4, n)
    t = np.arange(n) / 200.0

    def resonance(fn, zeta):                          # road -> load, a peak near fn [Hz]
        w = 2 * np.pi * fn
        return ([w * w * 1e5], [1.0, 2 * zeta * w, w * w])

    def exact_peak(pair, band):                       # of the sum of the two, on a fine grid
        ff = np.linspace(*band, 20001)
        h = sum(freqs(b, a, 2 * np.pi * ff)[1] for b, a in pair)
        return ff[np.argmax(np.abs(h))]

    front, rear = (resonance(3.0, 0.2), resonance(15.0, 0.1)), (resonance(4.0, 0.2), resonance(17.0, 0.1))
    hist = _static_hist(model, n, zr_f=z, zr_r=z)
    hist.update(fz_f=sum(lsim(r, z, t)[1] for r in front), fz_r=sum(lsim(r, z, t)[1] for r in rear))
    spec = lap_load_modes(model, hist, samples=2)["peaks_hz"]["spectrum"]
    # Welch at 200 Hz with 2048-sample segments: 0.1-Hz bins, and a noise-free linear response:
    # the H1 peak is the exact response's to within a bin or two (leakage and the linear
    # resampling of the histories in time)
    for j, pair in enumerate((front, rear)):
        assert spec["body"][j] == pytest.approx(exact_peak(pair, BODY_BAND), abs=0.2)
        assert spec["hub"][j] == pytest.approx(exact_peak(pair, HUB_BAND), abs=0.2)
    assert 2.5 < spec["body"][0] < 3.0 and 14.5 < spec["hub"][0] < 15.0


def test_load_modes_skip_the_nodes_of_a_lap_that_is_not_finite(lap):
    # a lap that spun on its way has NaN states at its end (the bench's hairpin variant on an
    # ISO C road crashed here with "Singular matrix"): those nodes are no linearisation points,
    # and a lap with none left reports no peaks instead of raising
    from inerter.solver.ocp.lap_linear import lap_load_modes, node_jacobians

    model, _, _ = lap
    hist = _static_hist(model, 6, v=2.5)
    for a in "fr":                                   # worked as a rough road works them
        hist[f"z_u{a}"], hist[f"w_u{a}"] = hist[f"z_u{a}"] - 0.01, hist[f"w_u{a}"] - 0.1
    hist["fz_f"] = hist["fz_r"] = np.zeros(6)
    clean = lap_load_modes(model, hist, samples=6)
    for k in ("u", "z_s"):
        hist[k] = hist[k].copy()
        hist[k][4:] = np.nan
    assert len(node_jacobians(model, hist, samples=6)) == 4
    part = lap_load_modes(model, hist, samples=6)
    np.testing.assert_allclose(part["vertical"], clean["vertical"])
    assert part["peaks_hz"]["linearised"]["hub"] == pytest.approx([15.0, 15.0], abs=0.5)
    hist["u"][:] = np.nan
    none = lap_load_modes(model, hist, samples=6)
    assert np.all(np.isnan(none["vertical"])) and np.all(np.isnan(none["peaks_hz"]["linearised"]["hub"]))
