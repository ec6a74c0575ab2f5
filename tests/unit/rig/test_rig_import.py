"""Rig CSV import: unit conversion, calibrations, CSV layouts, error attribution."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from inerter.errors import InputError
from inerter.rig.importer import CsvLayout, import_session, read_csv_columns

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "rig_csv"
G0 = 9.80665          # standard gravity [m/s^2]: "g" of an accelerometer calibration


@pytest.fixture(scope="module")
def imported():
    return import_session(FIXTURES / "rig_import.yaml")


def _raw(name: str) -> dict[str, np.ndarray]:
    lines = [ln for ln in (FIXTURES / name).read_text().splitlines() if not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {h: data[:, j] for j, h in enumerate(header)}


def test_fixture_converts_every_calibration_exactly(imported):
    session, text, inputs = imported
    raw = _raw("heave_20.csv")
    run = session.runs["heave_20"]
    assert session.sample_rate_hz == 50.0 and run.n_samples == raw["Time"].size
    for i, c in enumerate(("FL", "FR", "RL", "RR")):
        # the conversions of the config, written out by hand (float64 rounding only)
        np.testing.assert_allclose(run.signals["actuator_disp"][i], raw[f"Act_{c}"] * 1e-3, rtol=1e-14)
        np.testing.assert_allclose(run.signals["pad_acc"][i], raw[f"PadAcc_{c}"] * G0, rtol=1e-14)
        np.testing.assert_allclose(run.signals["pad_load"][i], raw[f"Load_{c}"], rtol=1e-14)
        np.testing.assert_allclose(run.signals["body_acc"][i], (raw[f"Body_{c}"] - 2500.0) / 100.0 * G0,
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(run.signals["hub_acc"][i], raw[f"Hub_{c}"] / 10.0 * G0, rtol=1e-14)
        np.testing.assert_allclose(run.signals["strut_disp"][i], -raw[f"Pot_{c}"] * 1e-3, rtol=1e-14)
    assert run.amplitude_m == pytest.approx(0.02) and run.f_end_hz == 10.0 and run.duration_s == 6.0
    assert session.runs["warp_4"].mode == "warp" and session.setups["inerter60"].inerter_fitted
    assert session.setups["soft"].settings()["clicks"] == 10          # mapping -> YAML text
    np.testing.assert_allclose(session.static.wheelbase_m, 1.6)
    np.testing.assert_allclose(session.static.corner_weight_kg, [122, 123, 179, 200])
    assert session.created.startswith("2012-05-03T14:00:00")
    assert [p.name for p in inputs] == ["rig_import.yaml", "heave_20.csv", "warp_4.csv"]
    assert text == (FIXTURES / "rig_import.yaml").read_text()


def _layout(**kw) -> CsvLayout:
    base = dict(delimiter=None, comment="#", skip_rows=0, decimal=".", time_column=None, time_factor=1.0)
    base.update(kw)
    return CsvLayout(**base)


def test_csv_layouts_semicolon_decimal_comma_preamble(tmp_path):
    p = tmp_path / "eu.txt"
    p.write_text("Dynosoft MX\nexported 03.05.2012\n// note\nt;a;b\n0;1,5;-2\n0,01;2,25;3e-3\n")
    out = read_csv_columns(p, _layout(skip_rows=2, comment="//", decimal=","), ["a", "b", "t"])
    np.testing.assert_array_equal(out["a"], [1.5, 2.25])
    np.testing.assert_array_equal(out["b"], [-2.0, 3e-3])
    tab = tmp_path / "tab.txt"
    tab.write_text("x\ty\n1\t2\n3\t4\n")
    np.testing.assert_array_equal(read_csv_columns(tab, _layout(), ["y"])["y"], [2.0, 4.0])


@pytest.mark.parametrize("body,phrase,where", [
    ("a,b\n1,2\n3,x\n", "cell 'x' is not a number", "line 3, column 'b'"),
    ("a,b\n1,2\n3,\n", "cell '' is not a number", "line 3, column 'b'"),
    ("a,b\n1,2\nnan,4\n", "non-finite value 'nan'", "line 3, column 'a'"),
    ("a,b\n1,2\n3,4,5\n", "has 3 fields", "line 3"),
    ("a,a\n1,2\n", "duplicate column 'a'", "line 1"),
    ("a,c\n1,2\n", "missing column 'b'", "line 1"),
    ("a,b\n", "no header and data rows", ""),
])
def test_csv_errors_name_file_line_and_column(tmp_path, body, phrase, where):
    p = tmp_path / "bad.csv"
    p.write_text(body)
    with pytest.raises(InputError) as info:
        read_csv_columns(p, _layout(), ["a", "b"])
    msg = str(info.value)
    assert str(p) in msg and phrase in msg and where in msg and "\n" not in msg, msg


def _variant(tmp_path, edit) -> Path:
    for f in FIXTURES.glob("*.csv"):
        shutil.copy(f, tmp_path / f.name)
    cfg = yaml.safe_load((FIXTURES / "rig_import.yaml").read_text())
    edit(cfg)
    out = tmp_path / "cfg.yaml"
    out.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return out


def test_per_run_column_override(tmp_path):
    def edit(cfg):
        cfg["runs"][0]["columns"] = {"pad_acc": ["PadAcc_FR", "PadAcc_FL", "PadAcc_RL", "PadAcc_RR"]}
    s, _, _ = import_session(_variant(tmp_path, edit))
    raw = _raw("heave_20.csv")
    # the run's own columns win over the channel map; the other run keeps the map's
    np.testing.assert_allclose(s.runs["heave_20"].signals["pad_acc"][0], raw["PadAcc_FR"] * G0, rtol=1e-14)
    np.testing.assert_allclose(s.runs["warp_4"].signals["pad_acc"][0], _raw("warp_4.csv")["PadAcc_FL"] * G0,
                               rtol=1e-14)


def test_data_errors_point_at_the_csv_column(tmp_path):
    """check_session finds the flat top; the message names the CSV file and its column."""
    for f in FIXTURES.glob("*.csv"):
        shutil.copy(f, tmp_path / f.name)
    shutil.copy(FIXTURES / "rig_import.yaml", tmp_path / "cfg.yaml")
    p = tmp_path / "warp_4.csv"
    lines = p.read_text().splitlines()
    header = lines[2].split(",")
    j = header.index("Body_RL")
    vals = np.array([float(ln.split(",")[j]) for ln in lines[3:]])
    rail = vals.max() - 0.2 * np.ptp(vals)      # a saturated amplifier: 20 % of the range flat
    out = lines[:3]
    for ln in lines[3:]:
        cells = ln.split(",")
        cells[j] = f"{min(float(cells[j]), rail):.6g}"
        out.append(",".join(cells))
    p.write_text("\n".join(out) + "\n")
    with pytest.raises(InputError) as info:
        import_session(tmp_path / "cfg.yaml")
    msg = str(info.value)
    assert msg.startswith(f"{p}: column 'Body_RL' (body_acc_RL): channel is clipped"), msg
