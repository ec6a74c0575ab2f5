"""inerter-rig/1: the spec of docs/rig-format.md as round-trip and rejection tests."""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest
from scipy import signal

from inerter.errors import InputError
from inerter.rig import (
    CHANNELS,
    CORNERS,
    MODES,
    RigRun,
    RigSession,
    RigSetup,
    RigStatic,
    channel_name,
    read_rig,
    write_rig,
)
from inerter.solver.estimation.frf import cpv_sweep

FS = 200.0


def _sdof(f_n: float, zeta: float, u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Base-excited SDOF transmissibility (2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2) of u."""
    w = 2 * np.pi * f_n
    return signal.lsim(([2 * zeta * w, w * w], [1, 2 * zeta * w, w * w]), u, t)[1]


def make_run(mode: str = "heave", setup: str = "soft", amplitude: float = 0.02, f0: float = 0.5,
             f1: float = 20.0, duration: float = 8.0, seed: int = 0) -> RigRun:
    """A synthetic run: plausible, noisy (so nothing is flat), correctly phased signals."""
    rng = np.random.default_rng(seed)
    sw = cpv_sweep(f0, f1, duration, amplitude, FS)
    t = sw.t
    sig = {q: np.empty((4, t.size)) for q in CHANNELS}
    for i, p in enumerate(MODES[mode]):
        x, acc = p * sw.displacement, p * sw.acceleration
        hub = _sdof(14.0, 0.3, x, t)
        body = _sdof(2.0, 0.35, x, t)
        noise = lambda scale: scale * rng.standard_normal(t.size)  # noqa: E731
        sig["actuator_disp"][i] = x + noise(1e-6)
        sig["pad_acc"][i] = acc + noise(0.05)
        sig["pad_load"][i] = 1500.0 + 2e5 * (x - hub) + noise(2.0)
        sig["hub_acc"][i] = _sdof(14.0, 0.3, acc, t) + noise(0.05)
        sig["body_acc"][i] = _sdof(2.0, 0.35, acc, t) + noise(0.02)
        sig["strut_disp"][i] = 0.6 * (hub - body) + 0.01 + noise(1e-6)
    return RigRun(mode=mode, amplitude_m=amplitude, f_start_hz=f0, f_end_hz=f1, duration_s=duration,
                  setup=setup, signals=sig)


def make_session() -> RigSession:
    static = RigStatic(corner_weight_kg=np.array([122.0, 123.0, 179.0, 200.0]),  # Fig. 4-25, car + driver
                       installation_ratio=np.array([1.5, 1.5, 1.67, 1.67]), wheelbase_m=1.6,
                       track_front_m=1.25, track_rear_m=1.2,
                       unsprung_mass_kg=np.array([15.0, 15.0, 17.0, 17.0]))
    setups = {"soft": RigSetup("springs: 100 lbf/in\ninerter: none\n", False),
              "inerter": RigSetup("springs: 100 lbf/in\ninertance: 60 kg\n", True)}
    runs = {"heave_20": make_run("heave", "soft"), "warp_4": make_run("warp", "inerter", 0.004, seed=1)}
    return RigSession(sample_rate_hz=FS, vehicle="OBU FS test car", static=static, setups=setups, runs=runs)


@pytest.fixture(scope="module")
def session() -> RigSession:
    return make_session()


@pytest.fixture(scope="module")
def good_file(tmp_path_factory, session):
    path = tmp_path_factory.mktemp("rig") / "good.h5"
    write_rig(path, session, config_text="x: 1\n", seeds={"noise": 0}, summary='{"ok": true}')
    return path


def test_round_trip_float64_is_exact(good_file, session):
    back = read_rig(good_file)
    assert back.vehicle == session.vehicle and back.sample_rate_hz == FS and back.created == session.created
    np.testing.assert_array_equal(back.static.corner_weight_kg, session.static.corner_weight_kg)
    np.testing.assert_array_equal(back.static.unsprung_mass_kg, session.static.unsprung_mass_kg)
    assert back.setups == session.setups
    for rid, run in session.runs.items():
        b = back.runs[rid]
        assert (b.mode, b.setup, b.sweep, b.f_start_hz, b.f_end_hz, b.duration_s) == \
            (run.mode, run.setup, run.sweep, run.f_start_hz, run.f_end_hz, run.duration_s)
        assert b.amplitude_m == pytest.approx(run.amplitude_m, rel=1e-15)  # stored in mm
        for q in CHANNELS:
            np.testing.assert_array_equal(b.signals[q], run.signals[q])
    assert back.runs["heave_20"].channel("body_acc", "RL") is not None
    np.testing.assert_allclose(back.time("heave_20")[1], 1 / FS)


def test_file_carries_spec_attrs_units_and_provenance(good_file):
    with h5py.File(good_file, "r") as h5:
        assert h5.attrs["schema"] == "inerter-rig/1" and h5.attrs["rig"] == "four-post"
        assert h5.attrs["seeds"] == '{"noise": 0}' and h5.attrs["summary"] == '{"ok": true}'
        assert h5["runs/heave_20"].attrs["amplitude_mm"] == pytest.approx(20.0)
        for q, unit in CHANNELS.items():
            assert h5[f"runs/warp_4/{q}_RR"].attrs["units"] == unit


def test_float32_storage_within_float32_rounding(tmp_path, session):
    p = write_rig(tmp_path / "f32.h5", session, dtype="float32", compression=None)
    back = read_rig(p)
    for q in CHANNELS:
        ref = session.runs["heave_20"].signals[q]
        # float32 keeps 24 bits: relative rounding <= 2^-24 of each value
        np.testing.assert_allclose(back.runs["heave_20"].signals[q], ref, rtol=2 ** -24, atol=0)


def test_file_from_another_tool_with_only_spec_attributes(tmp_path, session):
    """A file holding just the spec's attributes (no inerter provenance) is accepted."""
    p = tmp_path / "other.h5"
    run = session.runs["heave_20"]
    with h5py.File(p, "w") as h5:
        h5.attrs.update({"schema": "inerter-rig/1", "rig": "four-post", "sample_rate_hz": FS,
                         "vehicle": "other", "created": "2012-05-03T14:00:00Z"})
        st = h5.create_group("static")
        st["corner_weight_kg"] = [100.0, 100, 150, 150]
        st["installation_ratio"] = [1.5, 1.5, 1.5, 1.5]
        st.attrs.update({"wheelbase_m": 1.6, "track_front_m": 1.2, "track_rear_m": 1.2})
        h5.create_group("setups/base").attrs.update({"description": "k: 1", "inerter_fitted": False})
        g = h5.create_group("runs/r1")
        g.attrs.update({"mode": "heave", "amplitude_mm": 20, "f_start_hz": 0.5, "f_end_hz": 20,
                        "duration_s": 8, "sweep": "exponential-cpv", "setup": "base"})
        for q, unit in CHANNELS.items():
            for i, c in enumerate(CORNERS):
                g.create_dataset(channel_name(q, c), data=run.signals[q][i].astype(np.float32))
                g[channel_name(q, c)].attrs["units"] = unit
    s = read_rig(p)
    assert s.static.unsprung_mass_kg is None and s.runs["r1"].amplitude_m == pytest.approx(0.02)


def test_writer_refuses_overwrite_and_invalid_session_leaves_no_file(tmp_path, good_file, session):
    with pytest.raises(InputError, match="output exists"):
        write_rig(good_file, session)
    bad = make_session()
    bad.runs["heave_20"].signals["hub_acc"][2, 100] = np.nan
    out = tmp_path / "bad.h5"
    with pytest.raises(InputError, match="hub_acc_RL"):
        write_rig(out, bad)
    assert list(tmp_path.iterdir()) == []


def _edit(src, dst, edit):
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as h5:
        edit(h5)
    return dst


def _set(path, name, value):
    def f(h5):
        obj, attr = (path, name)
        h5[obj].attrs[attr] = value
    return f


def _delete(path):
    def f(h5):
        del h5[path]
    return f


def _del_attr(path, name):
    def f(h5):
        del h5[path].attrs[name]
    return f


def _replace(path, fn):
    def f(h5):
        ds = h5[path]
        data, units = fn(ds[()]), ds.attrs.get("units")
        del h5[path]
        h5[path] = data
        if units is not None:
            h5[path].attrs["units"] = units
    return f


def _clip(x):
    hi = x.max() - 0.03 * np.ptp(x)   # saturate the top 3 % of the range
    return np.minimum(x, hi)


R = "runs/heave_20"
BAD_CASES = {
    # id: (edit, the HDF5 path named in the message, a phrase of the message)
    "wrong_schema": (_set("/", "schema", "inerter-params/1"), "schema", "inerter-rig/1"),
    "unknown_schema": (_set("/", "schema", "rig/0"), "schema", "unknown schema"),
    "wrong_rig": (_set("/", "rig", "seven-post"), "/@rig", "four-post"),
    "no_sample_rate": (_del_attr("/", "sample_rate_hz"), "/@sample_rate_hz", "missing attribute"),
    "text_sample_rate": (_set("/", "sample_rate_hz", "200"), "/@sample_rate_hz", "a number"),
    "no_vehicle": (_del_attr("/", "vehicle"), "/@vehicle", "missing attribute"),
    "bad_created": (_set("/", "created", "yesterday"), "/@created", "ISO 8601"),
    "no_static": (_delete("static"), "/static", "missing group"),
    "no_corner_weight": (_delete("static/corner_weight_kg"), "/static/corner_weight_kg", "missing dataset"),
    "three_corner_weights": (_replace("static/corner_weight_kg", lambda a: a[:3]), "/static/corner_weight_kg",
                             "shape (4,)"),
    "negative_ir": (_replace("static/installation_ratio", lambda a: -a), "/static/installation_ratio", "> 0"),
    "no_wheelbase": (_del_attr("static", "wheelbase_m"), "/static/@wheelbase_m", "missing attribute"),
    "no_setups": (_delete("setups"), "/setups", "missing group"),
    "setup_bool_text": (_set("setups/soft", "inerter_fitted", "no"), "/setups/soft/@inerter_fitted",
                        "boolean"),
    "setup_bad_yaml": (_set("setups/soft", "description", "a: [1,"), "/setups/soft/@description", "YAML"),
    "unknown_setup": (_set(R, "setup", "stiff"), f"/{R}/@setup", "unknown setup 'stiff'"),
    "bad_mode": (_set(R, "mode", "bounce"), f"/{R}/@mode", "heave, pitch, roll, warp"),
    "bad_sweep": (_set(R, "sweep", "linear"), f"/{R}/@sweep", "exponential-cpv"),
    "no_amplitude": (_del_attr(R, "amplitude_mm"), f"/{R}/@amplitude_mm", "missing attribute"),
    "f_end_below_start": (_set(R, "f_end_hz", 0.4), f"/{R}/@f_end_hz", "f_end_hz > f_start_hz"),
    "low_sample_rate": (_set(R, "f_end_hz", 90.0), "/@sample_rate_hz", "below 2.5 x f_end_hz"),
    "missing_channel": (_delete(f"{R}/hub_acc_FR"), f"/{R}/hub_acc_FR", "missing channel"),
    "missing_units": (_del_attr(f"{R}/pad_load_RR", "units"), f"/{R}/pad_load_RR/@units",
                      "missing attribute"),
    "wrong_units": (_set(f"{R}/strut_disp_FL", "units", "mm"), f"/{R}/strut_disp_FL/@units", "'m'"),
    "int_channel": (_replace(f"{R}/body_acc_RL", lambda a: a.astype(np.int32)), f"/{R}/body_acc_RL", "float"),
    "unequal_lengths": (_replace(f"{R}/body_acc_RR", lambda a: a[:-5]), f"/{R}/body_acc_RR", "equal length"),
    "nan": (_replace(f"{R}/hub_acc_RL", lambda a: np.where(np.arange(a.size) == 77, np.nan, a)),
            f"/{R}/hub_acc_RL", "index 77"),
    "inf": (_replace(f"{R}/pad_acc_FL", lambda a: np.where(np.arange(a.size) == 5, np.inf, a)),
            f"/{R}/pad_acc_FL", "non-finite"),
    "clipped": (_replace(f"{R}/body_acc_FR", _clip), f"/{R}/body_acc_FR", "clipped"),
    "dead_sensor": (_replace(f"{R}/strut_disp_RR", lambda a: np.full_like(a, 0.01)), f"/{R}/strut_disp_RR",
                    "constant"),
    "wrong_phasing": (_replace(f"{R}/actuator_disp_RR", lambda a: -a), f"/{R}/actuator_disp_RR", "++++"),
    "short_record": (_set(R, "duration_s", 20.0), f"/{R}", "do not cover duration_s"),
    "amplitude_in_m": (_set(R, "amplitude_mm", 0.02), f"/{R}/@amplitude_mm", "posts move at most 15.6"),
    "no_runs": (lambda h5: [h5["runs"].__delitem__(k) for k in list(h5["runs"])], "/runs", "no runs"),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_file_gives_one_line_naming_file_and_field(case, good_file, tmp_path):
    edit, where, phrase = BAD_CASES[case]
    p = _edit(good_file, tmp_path / f"{case}.h5", edit)
    with pytest.raises(InputError) as info:
        read_rig(p)
    msg = str(info.value)
    assert "\n" not in msg and str(p) in msg and where in msg and phrase in msg, msg


def test_missing_and_non_hdf5_files(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        read_rig(tmp_path / "nope.h5")
    (tmp_path / "text.h5").write_text("time,x\n")
    with pytest.raises(InputError, match="not an HDF5 file"):
        read_rig(tmp_path / "text.h5")


def test_pad_load_flat_at_zero_is_lift_off_not_clipping(tmp_path):
    """The contact force cannot pull: a pad load sitting at 0 N is tyre lift-off and is accepted,
    while the same flat top at its maximum is rejected as clipping."""
    s = make_session()
    load = s.runs["heave_20"].signals["pad_load"]
    dyn = load[2] - 1500.0
    load[2] = np.maximum(1500.0 + 1.6 * 1500.0 * dyn / np.abs(dyn).max(), 0.0)
    back = read_rig(write_rig(tmp_path / "lift.h5", s))
    assert np.count_nonzero(back.runs["heave_20"].signals["pad_load"][2] == 0.0) > 10
    load[2] = -load[2] + 4000.0
    with pytest.raises(InputError, match="pad_load_RL: channel is clipped"):
        write_rig(tmp_path / "clip.h5", s)


def test_big_endian_float32_channels_from_other_tools_are_read(tmp_path, good_file, session):
    def to_big_endian(h5):
        for name in list(h5["runs/heave_20"]):
            path = f"runs/heave_20/{name}"
            data, units = h5[path][()], h5[path].attrs["units"]
            del h5[path]
            h5.create_dataset(path, data=data.astype(">f4"))
            h5[path].attrs["units"] = units
    p = _edit(good_file, tmp_path / "be.h5", to_big_endian)
    back = read_rig(p)
    np.testing.assert_allclose(back.runs["heave_20"].signals["hub_acc"],
                               session.runs["heave_20"].signals["hub_acc"], rtol=2 ** -24)


def test_the_same_units_written_another_way_are_read(tmp_path, good_file, session):
    # another tool may spell the table's units its own way (pint's: m/s**2, m s^-2, newton,
    # metre); the same unit to a factor of 1 is read, another scale (mm) stays refused above
    spell = {"m/s^2": "m s^-2", "N": "newton", "m": "metre"}

    def respell(h5):
        for name in h5[R]:
            ds = h5[f"{R}/{name}"]
            ds.attrs["units"] = spell[ds.attrs["units"]]
        h5[f"{R}/pad_acc_FL"].attrs["units"] = "m/s**2"
    back = read_rig(_edit(good_file, tmp_path / "spelt.h5", respell))
    np.testing.assert_array_equal(back.runs["heave_20"].signals["pad_load"],
                                  session.runs["heave_20"].signals["pad_load"])
