"""Acceptance of ``estimate`` on virtual rig sessions of the thesis test car (two seeds,
one with a linear and one with the exponential tyre of Table 5-8).

Targets (issue 3): k_s, c_s and every setup's b_s within 3 %; the tyre within 10 % (linear:
k_t, c_t; exponential: its describing-function curves over the measured amplitudes);
each parasitic parameter within 15 % or flagged with a standard error that covers the
truth (3 sigma); lift-off runs reported, not fitted.  Sweeps are shortened to 10 s to keep
the file fast; the shipped 60 s session is more accurate (bench/bench_estimate.py).
"""

from pathlib import Path

import numpy as np
import pytest
from rig_sessions import short_config

from inerter.config.node import ConfigNode
from inerter.rig.format import write_rig
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session
from inerter.solver.estimation.config import load_settings
from inerter.solver.estimation.pipeline import estimate
from inerter.solver.estimation.tyre_fit import describing_exponential

RUNS = [
    {"setup": "conventional", "mode": "heave", "amplitude": "25 mm"},
    {"setup": "conventional", "mode": "pitch", "amplitude": "25 mm"},
    {"setup": "conventional", "mode": "roll", "amplitude": "20 mm"},
    {"setup": "setup1", "mode": "heave", "amplitude": "25 mm"},
    {"setup": "setup3", "mode": "heave", "amplitude": "30 mm"},
    {"setup": "setup5", "mode": "heave", "amplitude": "35 mm"},
]
PARASITIC = ("k_m", "k_i", "k_m2", "c_m2", "c_m3")
LINEAR_TYRE = {
    "model": "linear",
    "front": {"k_t": "250 N/mm", "c_t": "400 N*s/m"},
    "rear": {"k_t": "240 N/mm", "c_t": "450 N*s/m"},
}


def _session(tmp, seed, tyre):
    # 1 kHz internal rate: the linear part is discretised exactly, the tyre by Heun (w dt < 0.25)
    cfg = short_config(
        seed=seed, duration="10 s", runs=RUNS, rates={"internal": "1000 Hz", "export": "125 Hz"}
    )
    if tyre == "linear":
        cfg["car"]["tyre"] = LINEAR_TYRE
    sess, rep = simulate_session(load_session(ConfigNode(cfg, "t.yaml")))
    path = write_rig(Path(tmp) / f"rig_{seed}.h5", sess, dtype="float32")
    return path, rep["truth"]


@pytest.fixture(
    scope="module", params=[(11, "linear"), (12, "exponential")], ids=["seed11-linear", "seed12-exp"]
)
def estimated(request, tmp_path_factory):
    seed, tyre = request.param
    path, truth = _session(tmp_path_factory.mktemp("rig"), seed, tyre)
    res = estimate([path], load_settings(None, tyre=tyre))
    return res, truth, tyre


def _entries(res, stage_setups=None):
    return [p for p in res.report["parameters"] if p["stage"] in ("1", "2", "3", "12")]


def test_springs_dampers_and_every_inertance_within_3_percent(estimated):
    res, truth, _ = estimated
    for p in _entries(res):
        tv = truth["setups"][p["setup"].split("+")[0]]["values"][p["axle"]][p["name"]]
        if p["name"] in ("k_s", "c_s", "b_s"):
            assert p["value"] == pytest.approx(tv, rel=0.03), p
        elif p["name"] in PARASITIC:
            ok = abs(p["value"] / tv - 1) < 0.15
            covered = p["flags"] and (p["stderr"] is None or abs(p["value"] - tv) < 3 * p["stderr"])
            assert ok or covered, p
    seen = {(p["setup"], p["axle"]) for p in _entries(res) if p["name"] == "b_s"}
    assert seen == {(s, ax) for s in ("setup1", "setup3") for ax in ("front", "rear")}


def test_tyre_within_10_percent(estimated):
    res, truth, tyre = estimated
    for axle in ("front", "rear"):
        got = {
            p["name"]: p["value"]
            for p in res.report["parameters"]
            if p["stage"] == "tyre" and p["axle"] == axle
        }
        tt = truth["tyre"][axle]
        if tyre == "linear":
            assert got["k_t"] == pytest.approx(tt["k_t"], rel=0.10)
            assert got["c_t"] == pytest.approx(tt["c_t"], rel=0.10)
        else:  # the curves the rig can see: weighted RMS error over the measured amplitudes
            d = res.tyre_data[axle]
            for amp, w, names in (
                ("deflection_amplitude", "weight_k", ("k_t0", "a", "b")),
                ("rate_amplitude", "weight_c", ("c_t0", "d", "n")),
            ):
                fit = describing_exponential(d[amp], *(got[n] for n in names))
                true = describing_exponential(d[amp], *(tt[n] for n in names))
                rms = np.sqrt(np.sum(d[w] * (fit / true - 1) ** 2) / np.sum(d[w]))
                assert rms < 0.10, (axle, names, rms)


def test_masses_inertias_and_liftoff(estimated):
    res, truth, _ = estimated
    rep = res.report
    assert list(rep["lifted_off"]) == ["r06_setup5_heave_35mm"]
    assert "setup5" not in {p["setup"] for p in rep["parameters"]}
    assert rep["setups"]["setup5"]["car"] is False
    got = {p["name"]: p for p in rep["parameters"] if p["stage"] in ("inertia", "static")}
    # 0.2 kg corner-weight noise and 1 % unsprung-mass tests: sprung mass to 0.5 %
    assert got["sprung_mass"]["value"] == pytest.approx(truth["sprung_mass"], rel=0.005)
    assert got["pitch_inertia"]["value"] == pytest.approx(truth["pitch_inertia"], rel=0.03)
    assert got["roll_inertia"]["value"] == pytest.approx(truth["roll_inertia"], rel=0.03)
    assert got["a"]["value"] == pytest.approx(truth["a"], rel=0.01)
    car = res.cars["setup1"]
    assert car.corners["RL"].network.values["b_s"] == pytest.approx(11.5, rel=0.03)


def test_installation_spring_is_the_corner_installation_stiffness(estimated):
    """The declared type 2's top-level k_i is written as Corner.installation_stiffness and the
    corner network is the rest; the wheel stiffness is unchanged (series combination, exact)."""
    from inerter.model.networks import parse_network

    res, _, _ = estimated
    rep = res.report
    assert rep["installation_spring"] == "k_i"
    for sid in ("conventional", "setup1"):
        declared = parse_network(rep["setups"][sid]["network"])
        for cn, ax in (("FL", "front"), ("RR", "rear")):
            c = res.cars[sid].corners[cn]
            vals = rep["setups"][sid]["values"][ax]
            assert c.installation_stiffness == vals["k_i"]
            assert "k_i" not in parse_network(c.network.expression).parameters
            w = np.array([2.0, 60.0, 200.0])
            k_rest = parse_network(c.network.expression).dynamic_stiffness(w, c.network.values)
            k_all = declared.dynamic_stiffness(w, vals)
            np.testing.assert_allclose(1 / (1 / k_rest + 1 / vals["k_i"]), k_all, rtol=1e-12)
