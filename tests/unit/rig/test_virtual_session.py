"""Virtual rig sessions: a valid inerter-rig/1 session, static tests, seeds, lift-off."""


import numpy as np
import pytest
from rig_sessions import short_config

from inerter.config.node import ConfigNode
from inerter.errors import InputError
from inerter.rig.format import check_session
from inerter.rig.virtual import simulate_session
from inerter.rig.virtual_config import load_session


def test_session_is_valid_rig_data_with_static_tests_and_liftoff():
    spec = load_session(ConfigNode(short_config(), "short.yaml"))
    sess, rep = simulate_session(spec)
    check_session(sess, "virtual")  # the reader's own rules (format, clipping, phasing)
    st = sess.static
    # IR test: 5 um / 10 um noise on 20 mm strokes -> < 0.1 %; unsprung test: 3 N on ~80 N -> < 1 %
    assert np.allclose(st.installation_ratio, [1.52, 1.52, 1.57, 1.57], rtol=1e-3)
    assert np.allclose(st.unsprung_mass_kg, [14, 14, 15, 15], rtol=1e-2)
    assert st.corner_weight_kg.sum() == pytest.approx(250 + 58, abs=1.0)
    lo = rep["liftoff"]
    assert min(lo["r01_conventional_heave_25mm"]["min_pad_ratio"]) > 0.3
    assert min(lo["r02_setup5_heave_35mm"]["min_pad_ratio"]) == 0.0  # heavy inertance lifts off
    run = sess.runs["r01_conventional_heave_25mm"]
    assert run.n_samples == int(8 * sess.sample_rate_hz)
    assert rep["truth"]["setups"]["setup5"]["values"]["rear"]["b_s"] == 56.5


def test_same_seed_same_numbers_other_seed_other_noise():
    runs = [{"setup": "setup1", "mode": "roll", "amplitude": "20 mm", "duration": "3 s"}]
    a, _ = simulate_session(load_session(ConfigNode(short_config(seed=3, runs=runs), "s.yaml")))
    b, _ = simulate_session(load_session(ConfigNode(short_config(seed=3, runs=runs), "s.yaml")))
    c, _ = simulate_session(load_session(ConfigNode(short_config(seed=4, runs=runs), "s.yaml")))
    ra, rb, rc = (next(iter(s.runs.values())).signals["hub_acc"] for s in (a, b, c))
    assert np.array_equal(ra, rb)
    assert not np.array_equal(ra, rc)


def test_absurd_car_geometry_is_refused():
    # a wheelbase in parsecs and an installation ratio of 1e12 were simulated (session 29)
    base = short_config()
    for key, value, field in (("wheelbase", "1565 parsec", "car.wheelbase"),
                              ("track_rear", "12 m", "car.track_rear"),
                              ("installation_ratio", {"front": 1e12, "rear": 1.57},
                               "car.installation_ratio.front")):
        cfg = {**base, "car": {**base["car"], key: value}}
        with pytest.raises(InputError, match=rf"{field}: .*out of range"):
            load_session(ConfigNode(cfg, "bad.yaml"))
    with pytest.raises(InputError, match=r"noise.strut_disp: .*out of range \(expected <= 0.1 m\)"):
        load_session(ConfigNode({**base, "noise": {"strut_disp": "10 parsec"}}, "bad.yaml"))


@pytest.mark.parametrize(
    "change, field",
    [
        ({"sweep": {"f_start": "0.5 Hz", "f_end": "90 Hz", "duration": "5 s"}}, "rates.export"),
        ({"runs": [{"setup": "nope", "mode": "heave", "amplitude": "25 mm"}]}, "runs[0].setup"),
        (
            {"runs": [{"setup": "setup1", "mode": "heave", "amplitude": "25 mm", "colour": "red"}]},
            "runs[0].colour",
        ),
        ({"effects": {"damper_top_mount": {"k_m": {"front": 1, "rear": 1}}}}, "effects.damper_top_mount"),
    ],
)
def test_bad_config_names_the_field(change, field):
    with pytest.raises(InputError) as err:
        load_session(ConfigNode(short_config(**change), "bad.yaml"))
    assert field in str(err.value) and "bad.yaml" in str(err.value)


def test_all_effects_switch_on_and_show_in_the_truth():
    cfg = short_config(
        seed=2,
        duration="4 s",
        runs=[{"setup": "setup5", "mode": "heave", "amplitude": "10 mm"}],
        rates={"internal": "1000 Hz", "export": "125 Hz"},
    )
    cfg["car"]["tyre"] = {
        "model": "linear",
        "front": {"k_t": "250 N/mm", "c_t": "300 N*s/m"},
        "rear": {"k_t": "250 N/mm", "c_t": "300 N*s/m"},
    }
    cfg["effects"] = {
        "tyre_nonlinear": {},
        "unsprung_mass_from_inertance": {"kappa": 0.05},
        "sprung_submass": {"mass": "30 kg", "stiffness": "60 N/mm", "damping": "600 N*s/m", "x": "0.2 m"},
        "damper_digressive": {
            "knee_velocity": {"front": "0.1 m/s", "rear": "0.1 m/s"},
            "high_speed_rate": {"front": "600 N*s/m", "rear": "600 N*s/m"},
        },
    }
    sess, rep = simulate_session(load_session(ConfigNode(cfg, "fx.yaml")))
    check_session(sess, "effects")
    t = rep["truth"]
    assert t["effects"] == [
        "tyre_nonlinear",
        "unsprung_mass_from_inertance",
        "sprung_submass",
        "damper_digressive",
    ]
    assert t["tyre"]["front"]["model"] == "exponential" and t["tyre"]["rear"]["b"] == 1200.0  # Table 5-8
    assert t["setups"]["setup5"]["unsprung_mass"]["RL"] == pytest.approx(15 + 0.05 * 56.5)
    # the submass weighs on the pads too (250 + 30 kg sprung); the static tests are made with the
    # first setup (conventional: no inertance, no unsprung growth)
    assert sess.static.corner_weight_kg.sum() == pytest.approx(280 + 58, abs=1.0)
