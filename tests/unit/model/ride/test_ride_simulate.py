"""Time-domain ride simulation: steady state vs FRF, convergence order, lift-off, parareal.

Tolerances.  Steady state vs FRF: the requirement is 1%; the FOH discretisation error of a
sine is ~(w h)^2 / 12 (1e-3 at 20 Hz, 1 kHz) plus the decayed start transient, so 1% holds
with margin.  Parareal vs step by step: stopped at 1e-7 of each state's magnitude, so
outputs agree to ~1e-6 relative.  Batch vs single: identical arithmetic per row (1e-12).
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.model.ride import frequency_response, full_car, half_car, quarter_car, simulate
from inerter.parameters import Axle, CarParameters, NetworkSpec, TyreSpec

ROOT = Path(__file__).resolve().parents[4]
THESIS_CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"


@pytest.fixture(scope="module")
def car():
    return CarParameters.load(THESIS_CAR)


def _linear(car):
    tyre = TyreSpec("linear", {"k_t": 300e3, "c_t": 500.0})
    return car.replace(corners={n: dataclasses.replace(c, tyre=tyre) for n, c in car.corners.items()})


def _sine(t, f0, amp, ramp=0.5):
    """Sine with a smooth (raised-cosine) start, and its exact rate."""
    w = 2 * np.pi * f0
    g = np.where(t < ramp, 0.5 - 0.5 * np.cos(np.pi * np.clip(t, 0, ramp) / ramp), 1.0)
    dg = np.where(t < ramp, 0.5 * np.pi / ramp * np.sin(np.pi * np.clip(t, 0, ramp) / ramp), 0.0)
    return amp * g * np.sin(w * t), amp * (dg * np.sin(w * t) + g * w * np.cos(w * t))


def _phasor(t, y, f0):
    """Complex amplitude of the f0 component (y = Re(z e^{jwt}) = Re z cos - Im z sin)."""
    A = np.stack([np.cos(2 * np.pi * f0 * t), -np.sin(2 * np.pi * f0 * t)], axis=1)
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return c[0] + 1j * c[1]


def _extras(car):
    """Heave element on the front axle, anti-roll bars, strut-frame values (x IR^2)."""
    corners = {
        n: dataclasses.replace(c, network=c.network.scaled(c.installation_ratio**2))
        for n, c in car.corners.items()
    }
    heave = NetworkSpec("parallel(k_h, series(c_h, k_hm))", {"k_h": 60e3, "c_h": 900.0, "k_hm": 4e5})
    return car.replace(
        corners=corners,
        network_frame="strut",
        axles={"front": Axle(heave, 1.3, 15e3), "rear": Axle(None, 1.0, 9e3)},
    )


@pytest.mark.parametrize("kind", ["quarter", "half", "full", "full_extras"])
def test_linear_steady_state_matches_frf(car, kind):
    build = {
        "quarter": lambda c: quarter_car(c, "FL"),
        "half": half_car,
        "full": full_car,
        "full_extras": lambda c: full_car(_extras(c)),
    }
    model = build[kind](_linear(car))
    fs, T, amp = 1000.0, 3.0, 5e-4  # small enough that no wheel lifts off
    t = np.arange(int(T * fs)) / fs
    n = len(model.inputs)
    pattern = np.array([1.0, -0.5, 0.7, 0.2][:n])  # all posts, different amplitudes
    names = [
        o
        for o in ("body_acc", "hub_acc", "cpl", "strut_disp", "ride_height", "pitch_acc")
        if o in model.available_outputs()
    ]
    for f0 in (3.0, 18.0):
        r, rd = _sine(t, f0, amp)
        res = simulate(model, t, r[:, None] * pattern, rd[:, None] * pattern, outputs=names)
        assert res.lift_off.max() == 0
        H = frequency_response(model, [f0], outputs=names, inputs=pattern)
        last = t >= T - 1.0
        for name in names:
            # sin input = Re(-j e^{jwt}): response phasor -j H amp
            z = np.array([_phasor(t[last], res[name][last, i], f0) for i in range(res[name].shape[1])])
            want = -1j * H[name][0, :, 0] * amp
            assert np.max(np.abs(z - want)) < 0.01 * np.max(np.abs(want)), (kind, f0, name)


def test_small_amplitude_nonlinear_tyre_is_linearised_model(car):
    # the exponential tyre linearised at 0 (k = a + k_t0, c = d + c_t0): at 1 um the nonlinearity is < 1e-3
    model = half_car(car)
    fs, T, amp, f0 = 1000.0, 3.0, 1e-6, 12.0
    t = np.arange(int(T * fs)) / fs
    r, rd = _sine(t, f0, amp)
    res = simulate(model, t, r[:, None] * [1.0, 1.0], rd[:, None] * [1.0, 1.0], outputs=["cpl"])
    H = frequency_response(model, [f0], outputs=["cpl"], inputs="heave")
    last = t >= T - 1
    z = np.array([_phasor(t[last], res["cpl"][last, i], f0) for i in range(2)])
    np.testing.assert_allclose(np.abs(z), np.abs(H["cpl"][0, :, 0]) * amp, rtol=0.01)


def test_second_order_convergence_with_nonlinear_tyre(car):
    # smooth exponential tyre, no lift-off: errors against a fine-step reference fall ~4x per halving
    model = quarter_car(car, "FL")
    T, f0, amp = 1.0, 9.0, 4e-3
    ref_h = 1 / 8000
    t_ref = np.arange(int(T / ref_h) + 1) * ref_h
    r, rd = _sine(t_ref, f0, amp, ramp=0.3)
    ref = simulate(model, t_ref, r, rd, outputs=["cpl", "body_acc"], segments=1)
    assert ref.lift_off.max() == 0
    errs = []
    for stride in (16, 8, 4):  # h = 2, 1, 0.5 ms
        res = simulate(
            model,
            t_ref[::stride],
            r[::stride],
            rd[::stride],
            outputs=["cpl", "body_acc"],
            segments=1,
            substeps=1,
        )
        errs.append(max(np.max(np.abs(res[k] - ref[k][::stride])) / np.max(np.abs(ref[k])) for k in res.data))
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(order > 1.7), (errs, order)
    assert errs[1] < 0.01  # 1 kHz is within 1% of the reference


def test_lift_off_contact_force_cannot_pull(car):
    # large road input at the hub mode: the wheel leaves the post, the total contact load stays >= 0
    model = quarter_car(car, "RL")
    fs, T = 1000.0, 2.0
    t = np.arange(int(T * fs)) / fs
    r, rd = _sine(t, 17.0, 0.012, ramp=0.2)
    res = simulate(model, t, r, rd, outputs=["cpl", "hub_acc"], segments=8)
    assert res.segments == 8  # parareal converged through the lift-off
    total = res["cpl"][:, 0] + res.static[0]
    assert res.lift_off[0] > 0.01
    assert total.min() >= -1e-9 * res.static[0]
    seq = simulate(model, t, r, rd, outputs=["cpl", "hub_acc"], segments=1)  # parareal through lift-off
    assert np.max(np.abs(seq["cpl"] - res["cpl"])) < 1e-5 * res.static[0]
    lin = simulate(model, t, r, rd, outputs=["cpl"], nonlinear=False)
    assert (lin["cpl"][:, 0] + res.static[0]).min() < -0.1 * res.static[0]  # the linear model would pull


def test_parareal_equals_step_by_step(car):
    model = full_car(car)
    fs, T = 1000.0, 8.0
    t = np.arange(int(T * fs)) / fs
    f0, f1 = 0.5, 30.0
    k = (f1 / f0) ** (1 / T)
    phase = 2 * np.pi * f0 * (k**t - 1) / np.log(k)  # exponential sweep, eq. (4.12)
    road = (0.02 * f0 / (f0 * k**t) * np.sin(phase) * np.clip(t / 0.5, 0, 1))[:, None] * [1.0, 0.9, -0.8, 1.1]
    names = ["cpl", "body_acc", "strut_disp", "roll_acc"]
    seq = simulate(model, t, road, outputs=names, segments=1)
    par = simulate(model, t, road, outputs=names, segments=16)
    assert par.segments == 16 and 1 < par.passes < 16
    for name in names:
        assert np.max(np.abs(par[name] - seq[name])) < 1e-5 * np.max(np.abs(seq[name])), name


def test_batch_rows_equal_single_runs_and_deterministic(car):
    # the second design has no inertance: its realisation prunes the inerter branch and is
    # padded to the batch's state count
    cs, bs = np.array([800.0, 2500.0]), np.array([20.0, 0.0])
    batch = car.with_network_values(c_s=cs, b_s=bs)
    t = np.arange(1500) / 1000.0
    r, rd = _sine(t, 6.0, 0.004)
    road = np.stack([r, 0.5 * r], axis=1)
    rb = simulate(half_car(batch), t, road, outputs=["cpl", "ride_height", "wdist"], segments=1)
    assert rb["cpl"].shape == (2, t.size, 2) and rb["wdist"].shape == (2, t.size, 1)
    for i in range(2):
        ri = simulate(
            half_car(car.with_network_values(c_s=cs[i], b_s=bs[i])),
            t,
            road,
            outputs=["cpl", "ride_height", "wdist"],
            segments=1,
        )
        for name in ri.data:
            np.testing.assert_allclose(rb[name][i], ri[name], rtol=1e-12, atol=1e-12 * np.abs(ri[name]).max())
    once = simulate(half_car(batch), t, road, outputs=["cpl"])  # default path
    again = simulate(half_car(batch), t, road, outputs=["cpl"])
    assert np.array_equal(again["cpl"], once["cpl"])


def test_wdist_is_exact_eq_4_23_of_total_loads(car):
    model = half_car(car)
    t = np.arange(1000) / 1000.0
    r, rd = _sine(t, 4.0, 0.01)
    res = simulate(model, t, np.stack([r, -r], 1), outputs=["cpl", "wdist"])
    W = model.static_axle_loads()
    FF, FR = W["front"][0] + res["cpl"][:, 0], W["rear"][0] + res["cpl"][:, 1]
    expect = 100 * FF / (FF + FR) - 100 * W["front"][0] / (W["front"][0] + W["rear"][0])
    np.testing.assert_allclose(res["wdist"][:, 0], expect, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize(
    "road, field",
    [
        (np.full((100, 2), np.nan), "road"),
        (np.zeros((99, 2)), "road"),
        (np.zeros((100, 3)), "road"),
    ],
)
def test_bad_road_is_input_error(car, road, field):
    with pytest.raises(InputError) as exc:
        simulate(half_car(car), np.arange(100) / 1000.0, road)
    assert exc.value.field == field


def test_non_uniform_time_is_input_error(car):
    t = np.arange(100) / 1000.0
    t[50] += 1e-4
    with pytest.raises(InputError, match="uniform"):
        simulate(half_car(car), t, np.zeros((100, 2)))


def test_one_road_per_design(car):
    # a (batch, N, posts) road: row i of the batch sees road i
    batch = car.with_network_values(c_s=np.array([900.0, 2000.0]))
    t = np.arange(800) / 1000.0
    r1, _ = _sine(t, 5.0, 0.003)
    r2, _ = _sine(t, 11.0, 0.002)
    roads = np.stack([np.stack([r1, r1], 1), np.stack([r2, -r2], 1)])
    rb = simulate(half_car(batch), t, roads, outputs=["cpl"], segments=1)
    for i in range(2):
        ri = simulate(
            half_car(car.with_network_values(c_s=batch.corners["FL"].network.values["c_s"][i])),
            t,
            roads[i],
            outputs=["cpl"],
            segments=1,
        )
        np.testing.assert_allclose(rb["cpl"][i], ri["cpl"], rtol=1e-12, atol=1e-9)


def test_light_hub_gets_internal_substeps(car):
    # a 3 kg hub on the thesis tyre: d dt / m_u > 1 would make the explicit correction unstable
    # at 1 kHz; the automatic substeps keep it stable and agree with a 4x finer output grid
    # (both are converged discretisations: 2% covers the 2nd-order error of the coarser one)
    light = car.replace(
        corners={n: dataclasses.replace(c, unsprung_mass=3.0) for n, c in car.corners.items()}
    )
    model = quarter_car(light, "FL")
    t = np.arange(1500) / 1000.0
    r, rd = _sine(t, 9.0, 0.003, ramp=0.3)
    res = simulate(model, t, r, rd, outputs=["cpl"], segments=1)
    assert res.substeps >= 2 and np.all(np.isfinite(res["cpl"]))
    tf = np.arange(6000) / 4000.0
    rf, rdf = _sine(tf, 9.0, 0.003, ramp=0.3)
    fine = simulate(model, tf, rf, rdf, outputs=["cpl"], segments=1)
    scale = np.abs(fine["cpl"]).max()
    assert np.max(np.abs(res["cpl"][:, 0] - fine["cpl"][::4, 0])) < 0.02 * scale
    assert simulate(quarter_car(car, "FL"), t, r, rd, outputs=["cpl"]).substeps == 1


def test_parareal_windows_and_fallback_equal_step_by_step(car, monkeypatch):
    import inerter.model.ride.segments as seg

    model = half_car(car)
    t = np.arange(6000) / 1000.0
    r, rd = _sine(t, 7.0, 0.01)
    road = np.stack([r, 0.8 * r], axis=1)
    ref = simulate(model, t, road, outputs=["cpl", "ride_height"], segments=1)
    monkeypatch.setattr(seg, "WINDOW", 1600)  # 4 windows of 8 segments, chained end states
    win = simulate(model, t, road, outputs=["cpl", "ride_height"], segments=8)
    assert win.segments == 8
    monkeypatch.setattr(seg, "MAX_ITER", 1)  # parareal cannot converge: step by step instead
    fall = simulate(model, t, road, outputs=["cpl", "ride_height"], segments=8)
    assert fall.segments == 1
    for name in ref.data:
        scale = np.max(np.abs(ref[name]))
        assert np.max(np.abs(win[name] - ref[name])) < 1e-5 * scale, name
        np.testing.assert_array_equal(fall[name], ref[name])


def test_statistics_without_time_histories(car):
    # store=False keeps only RMS and peak (large optimiser batches); they equal the statistics
    # of the stored histories from stats_from on
    batch = car.with_network_values(c_s=np.array([900.0, 2400.0]))
    t = np.arange(3000) / 1000.0
    r, rd = _sine(t, 8.0, 0.004)
    road = np.stack([r, -r], axis=1)
    names = ["cpl", "ride_height", "wdist"]
    full = simulate(half_car(batch), t, road, outputs=names, stats_from=1.0, segments=1)
    lean = simulate(half_car(batch), t, road, outputs=names, stats_from=1.0, segments=1, store=False)
    assert lean.data == {}
    keep = t >= 1.0
    for name in names:
        y = full[name][:, keep]
        np.testing.assert_allclose(lean.rms[name], np.sqrt(np.mean(y**2, axis=1)), rtol=1e-12)
        np.testing.assert_allclose(lean.peak[name], np.abs(y).max(axis=1), rtol=1e-12)
        np.testing.assert_allclose(full.rms[name], lean.rms[name], rtol=1e-12)
