"""The MLOA's settings (``mloa_settings``): keys, units and ranges checked once, at the load boundary."""

from __future__ import annotations

import numpy as np
import pytest

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.solver.ocp.mloa import _drivers
from inerter.solver.ocp.mloa_settings import MloaSettings


def test_settings_validate_keys_units_and_ranges():
    st = MloaSettings.from_config(ConfigNode({"f_max": "30 Hz", "track_margin": "80 cm"}, "lts.yaml", "mloa"))
    assert st.f_max == 30.0 and st.track_margin == pytest.approx(0.8)
    st = MloaSettings.from_config(ConfigNode({"slip_limit": "17 deg"}, "lts.yaml", "mloa"))
    assert st.slip_limit == pytest.approx(17.0 * np.pi / 180.0)           # SI inside: rad
    st = MloaSettings.from_config(ConfigNode({"spin_margin": "0.72 km/h"}, "lts.yaml", "mloa"))
    assert st.spin_margin == pytest.approx(0.2) and MloaSettings().spin_margin == 0.1
    with pytest.raises(InputError, match=r"mloa.spin_margin.*expected >= 0 m/s"):
        MloaSettings.from_config(ConfigNode({"spin_margin": -1}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="slip_limit"):
        MloaSettings.from_config(ConfigNode({"slip_limit": -0.1}, "lts.yaml", "mloa"))
    st = MloaSettings.from_config(ConfigNode({"slip_limit": "auto"}, "lts.yaml", "mloa"))
    assert st.slip_limit == "auto"
    with pytest.raises(InputError, match=r"lts.yaml: mloa.slip_limit: got 'autox' \(expected auto or an"):
        MloaSettings.from_config(ConfigNode({"slip_limit": "autox"}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match=r"mloa.slip_peak_factor.*expected >= 1"):
        MloaSettings.from_config(ConfigNode({"slip_peak_factor": 0.5}, "lts.yaml", "mloa"))
    st = MloaSettings.from_config(ConfigNode({"polish_stall_eval": 0}, "lts.yaml", "mloa"))
    assert st.polish_stall_eval == 0 and MloaSettings().polish_stall_eval == 40
    with pytest.raises(InputError, match=r"mloa.polish_stall_eval"):
        MloaSettings.from_config(ConfigNode({"polish_stall_eval": -1}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="mloa.f_maxx"):
        MloaSettings.from_config(ConfigNode({"f_maxx": 3}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="ds_min"):
        MloaSettings.from_config(ConfigNode({"ds_min": "1 m", "ds_max": "0.5 m"}, "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="unknown key"):
        MloaSettings.from_mapping({"steps": 3})
    with pytest.raises(InputError, match="preview"):
        _drivers(MloaSettings(steering={"model": "nonexistent"}))
    # driver parameters are checked at load against the driver's own (a unit string where a
    # number goes, an unknown name), naming the file and the full field
    bad_unit = r"lts.yaml: mloa.speed_driver.offset_speed: '3 m/s' \(expected a finite"
    with pytest.raises(InputError, match=bad_unit):
        MloaSettings.from_config(ConfigNode({"speed_driver": {"model": "pid", "offset_speed": "3 m/s"}},
                                            "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="mloa.steering.k_yawx: unknown parameter"):
        MloaSettings.from_config(ConfigNode({"steering": {"model": "preview", "k_yawx": 0.1}},
                                            "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="mloa.steering.preview_times"):
        MloaSettings.from_config(ConfigNode({"steering": {"model": "preview", "preview_times": [0.3, "x"]}},
                                            "lts.yaml", "mloa"))
    with pytest.raises(InputError, match="mloa.pedal.*model"):
        MloaSettings.from_config(ConfigNode({"pedal": {"k_r": 0.1}}, "lts.yaml", "mloa"))
    # and their ranges: gains and weights >= 0, limits, widths and preview times > 0, the
    # saturation one of its two names
    for node, match in (({"speed_driver": {"model": "pid", "kp": -0.6}},
                         r"mloa.speed_driver.kp: .*\(expected >= 0\)"),
                        ({"speed_driver": {"model": "pid", "saturation": "hard"}},
                         r"mloa.speed_driver.saturation: 'hard' \(expected one of clip, tanh\)"),
                        ({"steering": {"model": "preview", "preview_times": [0.3, 0.0]}},
                         r"mloa.steering.preview_times: .*\(expected > 0\)"),
                        ({"steering": {"model": "preview", "delta_max": 0}}, r"mloa.steering.delta_max"),
                        ({"pedal": {"model": "yaw-feedback", "k_r": -0.1}}, r"mloa.pedal.k_r")):
        with pytest.raises(InputError, match=match):
            MloaSettings.from_config(ConfigNode(node, "lts.yaml", "mloa"))
    tanh = {"speed_driver": {"model": "pid", "saturation": "tanh", "ki": 0}}
    st = MloaSettings.from_config(ConfigNode(tanh, "lts.yaml", "mloa"))
    assert st.speed_driver["saturation"] == "tanh" and st.speed_driver["ki"] == 0
    st = MloaSettings.from_config(ConfigNode({"speed_driver": {"model": "pid", "kd": "auto", "kp": 1}},
                                             "lts.yaml", "mloa"))
    assert st.speed_driver["kp"] == 1
    st = MloaSettings.from_config(ConfigNode({"solver": "windows", "window_iter": 20, "max_sweeps": 2,
                                              "brake_limit": "bias"}, "lts.yaml", "mloa"))
    assert (st.solver, st.window_iter, st.max_sweeps, st.brake_limit) == ("windows", 20, 2, "bias")
    for bad, field in (({"brake_limit": "ideal"}, "brake_limit"), ({"window_solver": "windows"},
                                                                   "window_solver"),
                       ({"max_sweeps": 0}, "max_sweeps")):
        with pytest.raises(InputError, match=field):
            MloaSettings.from_config(ConfigNode(bad, "lts.yaml", "mloa"))


def test_warm_whole_lap_is_a_boolean_off_by_default():
    assert MloaSettings.from_mapping({}).warm_whole_lap is False
    assert MloaSettings.from_mapping({"warm_whole_lap": True}).warm_whole_lap is True
    on = MloaSettings.from_config(ConfigNode({"warm_whole_lap": True}, "lts.yaml", "mloa"))
    assert on.warm_whole_lap is True
    with pytest.raises(InputError, match=r"mloa.warm_whole_lap: got 'sometimes' \(expected true or false\)"):
        MloaSettings.from_config(ConfigNode({"warm_whole_lap": "sometimes"}, "lts.yaml", "mloa"))


@pytest.mark.parametrize("key, value, match", [
    # each accepted before (session 29's fuzz pass); an absurd grid or tolerance ran a lap
    ("spacing_max", "1e12 m", r"mloa.spacing_max: value 1e\+12 m out of range \(expected <= 1000 m\)"),
    ("section_min", 1e12, r"mloa.section_min: .*<= 10000 m"),
    ("section_transition", 1e12, r"mloa.section_transition: .*<= 1000 m"),
    ("gtol", 1e12, r"mloa.gtol: .*<= 0.1 s"),           # stopped at once and said converged
    ("v_max", "1e12 m/s", r"mloa.v_max: .*<= 200 m/s"),
    ("lateral_acc", 1e12, r"mloa.lateral_acc: .*<= 100 m/s\^2"),
    ("min_relaxation", 1e12, r"mloa.min_relaxation: .*<= 5 m"),
    ("contact_length", 1e12, r"mloa.contact_length: .*<= 2 m"),   # a traceback in the road filter
    ("jit_flags", "O2", r"mloa.jit_flags: 'O2' is not a compiler option"),
])
def test_absurd_settings_are_refused(key, value, match):
    with pytest.raises(InputError, match=match):
        MloaSettings.from_config(ConfigNode({key: value}, "lts.yaml", "mloa"))


def test_flags_the_compiler_refuses_are_refused_at_load():
    # a word that is no option, or an option the compiler does not know, failed the jit and the
    # lap ran interpreted, ~5x slower, without a word
    import shutil

    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("no C compiler")
    with pytest.raises(InputError, match=r"mloa.jit_flags: the C compiler refuses them: .*no-such-flag"):
        MloaSettings.from_config(ConfigNode({"jit_flags": "-O2 -fno-such-flag"}, "lts.yaml", "mloa"))
    st = MloaSettings.from_config(ConfigNode({"jit_flags": "-O1 -fno-math-errno"}, "lts.yaml", "mloa"))
    assert st.jit_flags == "-O1 -fno-math-errno"
    # jit off: the flags are not compiled with, so not checked
    off = {"jit": False, "jit_flags": "-fno-such-flag"}
    st = MloaSettings.from_config(ConfigNode(off, "lts.yaml", "mloa"))
    assert st.jit is False
