"""validate: the model simulated with measured post inputs and processed like the measurement."""

import dataclasses

import numpy as np
import pytest

from inerter.model.networks import parse_network
from inerter.model.ride import frequency_response, full_car
from inerter.parameters.car import NetworkSpec
from inerter.parameters.params_file import read_params
from inerter.rig.format import read_rig
from inerter.solver.estimation.run_frfs import run_frfs
from inerter.solver.estimation.static import G
from inerter.solver.validation.compare import validate_session
from inerter.solver.validation.simulate import simulate_run, split_installation_spring


def test_simulated_channels_processed_like_measurement_match_exact_frf(linear_case):
    """The simulated run's FRF (time domain + the rig estimator) equals the ride model's exact
    FRF: independent paths (discrete-time simulation + local polynomial FRF vs linear solve)."""
    pf = read_params(linear_case["params"])
    sess = read_rig(linear_case["rig"])
    rid, run = next((k, r) for k, r in sess.runs.items() if r.mode == "heave" and r.setup == "setup1")
    car = pf.cars["setup1"]
    sim = simulate_run(car, run, sess.sample_rate_hz)
    assert np.all(sim.pop("lift_off") == 0.0)
    from inerter.rig.format import RigRun

    srun = RigRun(
        mode=run.mode,
        amplitude_m=run.amplitude_m,
        f_start_hz=run.f_start_hz,
        f_end_hz=run.f_end_hz,
        duration_s=run.duration_s,
        setup=run.setup,
        signals=sim,
    )
    st = sess.static
    fr = run_frfs(
        rid,
        srun,
        sess.sample_rate_hz,
        st.unsprung_mass_kg,
        st.installation_ratio,
        np.asarray(st.corner_weight_kg) * G,
        (1.0, 20.0),
    )
    ex = frequency_response(full_car(car), fr.freq, outputs=["body_acc", "hub_acc", "cpl"], inputs=None)
    post = fr.channels["actuator_disp"]  # measured post phasing (4, m)
    for q, qe in (("body_acc", "body_acc"), ("hub_acc", "hub_acc"), ("pad_load", "cpl")):
        exact = np.einsum("fcp,pf->cf", ex[qe], post)
        scale = np.abs(exact).max(axis=1, keepdims=True)
        # 2 % of the channel's peak: FOH discretisation at 10x f_end, decimation filter edge, and
        # the measured post noise that drives the simulation
        assert np.abs(fr.channels[q] - exact).max() < 0.02 * scale.max(), q


def test_truth_structure_validates_and_a_wrong_damper_does_not(linear_case):
    pf = read_params(linear_case["params"])
    sess = read_rig(linear_case["rig"])
    good = validate_session(pf, sess).report
    # noise-level agreement: the model structure is the truth's (type 1, linear tyre)
    assert good["overall_error_full"] < 4.0
    assert set(good["table_full"]) >= {"Front Body Acc", "Rear CPL", "Front Hub Acc"}
    bad_cars = {}
    for sid, car in pf.cars.items():
        bad_cars[sid] = car.with_network_values("front", c_s=2.0 * car.corners["FL"].network.values["c_s"])
    bad = validate_session(dataclasses.replace(pf, cars=bad_cars), sess).report
    assert (
        bad["table_full"]["Front Body Acc"][next(iter(sess.runs))]
        > 2.0 * good["table_full"]["Front Body Acc"][next(iter(sess.runs))]
    )
    assert bad["overall_error_full"] > 1.5 * good["overall_error_full"]


def test_unknown_setup_is_input_error(linear_case):
    from inerter.errors import InputError

    pf = read_params(linear_case["params"])
    sess = read_rig(linear_case["rig"])
    only = {"conventional": pf.cars["conventional"]}
    with pytest.raises(InputError, match="setup1"):
        validate_session(dataclasses.replace(pf, cars=only, default_setup="conventional"), sess)


def test_split_installation_spring_keeps_wheel_stiffness(linear_case):
    pf = read_params(linear_case["params"])
    car = pf.car
    corners = {
        c: dataclasses.replace(
            v, network=NetworkSpec(f"series(k_i, {v.network.expression})", {**v.network.values, "k_i": 1.2e6})
        )
        for c, v in car.corners.items()
    }
    car2 = split_installation_spring(car.replace(corners=corners), "k_i")
    c = car2.corners["FL"]
    assert c.installation_stiffness == pytest.approx(1.2e6)
    assert "k_i" not in parse_network(c.network.expression).parameters
    w = np.array([10.0, 100.0])
    k_full = parse_network(corners["FL"].network.expression).dynamic_stiffness(
        w, corners["FL"].network.values
    )
    k_rest = parse_network(c.network.expression).dynamic_stiffness(w, c.network.values)
    assert 1 / (1 / k_rest + 1 / 1.2e6) == pytest.approx(k_full, rel=1e-12)
