"""Road profiles: PSD of synthesised profiles (Welch), eq. 4.8-4.11, seeds, wheel delays."""

import numpy as np
import pytest
import yaml
from scipy.signal import welch

from inerter.config import ConfigNode
from inerter.errors import InputError
from inerter.track.road import (
    ISO_8608_CLASSES,
    generate,
    iso8608,
    load_profile,
    profile_from_config,
    psd_spatial,
    psd_temporal,
)


def test_generated_profile_psd_matches_target_welch():
    g0, w, ref = iso8608("C")
    prof = generate(20000.0, g0=g0, waviness=w, omega_ref=ref, seed=11, ds=0.05, band=(0.01, None),
                    lines=("left",))
    f, p = welch(prof.z["left"], fs=1 / 0.05, nperseg=2**14)
    target = psd_spatial(f[1:], g0, w, ref)
    # compare octave-band averages between 0.05 and 3.2 cycle/m: Welch with 50 %-overlapping Hann
    # segments of 819 m averages ~48 periodograms, and each octave holds >= 40 bins, so a band
    # scatters by a few percent; the stated tolerance is 10 % (a 5 % amplitude error, 10 % in PSD,
    # is at its edge; the lowest octave has the fewest bins and sets the margin)
    edges = 0.05 * 2.0 ** np.arange(0, 7)
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        m = (f[1:] >= lo) & (f[1:] < hi)
        ratio = np.mean(p[1:][m]) / np.mean(target[m])
        assert ratio == pytest.approx(1.0, abs=0.10), (lo, hi)


def test_variance_equals_sum_of_psd_lines():
    # random phases on the FFT grid: the variance is exactly sum_k G(Omega_k) dOmega; with n = 2 it
    # also approaches the band integral G0 ref^2 (1/lo - 1/hi) (discretisation < 1 % here)
    g0, w, ref, length, lo, hi = 1e-6, 2.0, 1.0, 5000.0, 0.05, 2.0
    prof = generate(length, g0=g0, waviness=w, omega_ref=ref, seed=1, ds=0.1, band=(lo, hi),
                    lines=("centre",))
    om = np.arange(1, 100000) / length
    om = om[(om >= lo) & (om <= hi)]
    exact = np.sum(psd_spatial(om, g0, w, ref)) / length
    assert np.var(prof.z["centre"]) == pytest.approx(exact, rel=1e-10)
    assert np.var(prof.z["centre"]) == pytest.approx(g0 * ref**2 * (1 / lo - 1 / hi), rel=0.01)


def test_seeds_reproduce_and_lines_differ():
    kw = dict(g0=64e-6, waviness=2.0, omega_ref=0.1, ds=0.1)
    a = generate(1000.0, seed=5, **kw)
    b = generate(1000.0, seed=5, **kw)
    c = generate(1000.0, seed=6, **kw)
    np.testing.assert_array_equal(a.z["left"], b.z["left"])
    assert not np.allclose(a.z["left"], c.z["left"])
    assert abs(np.corrcoef(a.z["left"], a.z["right"])[0, 1]) < 0.3  # independent streams


def test_rear_wheel_follows_front_delayed_by_wheelbase():
    prof = generate(800.0, g0=64e-6, waviness=2.0, omega_ref=0.1, seed=2, ds=0.05)
    s = np.linspace(0.0, 1600.0, 777)
    wb = 3.6
    w = prof.wheel_inputs(s, wb)
    np.testing.assert_allclose(w["rear_left"], prof.elevation("left", s - wb), atol=0)
    np.testing.assert_allclose(w["front_right"], prof.elevation("right", s), atol=0)
    # periodic over the lap: one lap later the same road
    np.testing.assert_allclose(prof.elevation("left", s + 800.0), prof.elevation("left", s), atol=1e-12)
    front, rear = prof.axle_inputs(np.array([10.0]), wb)
    assert rear[0] == pytest.approx(prof.elevation("left", 10.0 - wb))
    np.testing.assert_array_equal(prof.height(s), prof.elevation("left", s))   # single-track input


def test_temporal_psd_eq_4_11():
    # G_f(f) df = G(Omega) dOmega with Omega = f / V  =>  G_f(f) = G(f / V) / V
    g0, w, ref, v = 3e-6, 2.4, 0.1, 55.0
    f = np.logspace(-1, 2, 7)
    np.testing.assert_allclose(psd_temporal(f, g0, w, v, ref), psd_spatial(f / v, g0, w, ref) / v, rtol=1e-12)


def test_iso_classes_step_by_four():
    vals = list(ISO_8608_CLASSES.values())
    np.testing.assert_allclose(np.array(vals[1:]) / np.array(vals[:-1]), 4.0)
    assert ISO_8608_CLASSES["A"] == pytest.approx(16e-6)
    with pytest.raises(InputError):
        iso8608("Z")


def test_profile_from_config_and_file(tmp_path):
    node = ConfigNode(yaml.safe_load("iso_class: B\nseed: 3\nds: 0.1 m\nlines: [centre]\n"), "r.yaml")
    prof = profile_from_config(node, 500.0)
    assert list(prof.z) == ["centre"] and prof.length == 500.0
    csv = tmp_path / "p.csv"
    s = np.arange(0.0, 100.0, 0.5)
    csv.write_text("# s_m,z_left_m,z_right_m\n" + "".join(f"{a},{np.sin(a)},{np.cos(a)}\n" for a in s))
    node = ConfigNode({"file": "p.csv"}, "r.yaml")
    prof = profile_from_config(node, 100.0, base_dir=tmp_path)
    assert prof.length == pytest.approx(100.0)
    np.testing.assert_allclose(prof.elevation("left", s), np.sin(s), atol=1e-12)
    with pytest.raises(InputError, match="r.yaml: iso_class"):
        profile_from_config(ConfigNode({"seed": 1}, "r.yaml"), 100.0)
    with pytest.raises(InputError, match="r.yaml: seed"):
        profile_from_config(ConfigNode({"iso_class": "A"}, "r.yaml"), 100.0)
    with pytest.raises(InputError, match="r.yaml: psd.G0"):
        profile_from_config(ConfigNode({"psd": {"G0": -1, "waviness": 2}, "seed": 1}, "r.yaml"), 100.0)
    with pytest.raises(InputError, match="r.yaml: colour"):
        profile_from_config(ConfigNode({"iso_class": "A", "seed": 1, "colour": 1}, "r.yaml"), 100.0)
    bad = tmp_path / "b.csv"
    bad.write_text("# s_m,z_m\n0,0\n1,0\n1,0\n2,0\n")
    with pytest.raises(InputError, match="does not increase"):
        load_profile(bad)
