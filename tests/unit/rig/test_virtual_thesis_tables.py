"""The shipped virtual session config reproduces the thesis tables it cites (Tables 5-7,
5-8, 5-11 to 5-15), read from the thesis text itself; skipped when ../shared is absent."""

import re
from pathlib import Path

import pytest

from inerter.config.node import load_yaml
from inerter.rig.virtual_config import load_session

REPO = Path(__file__).resolve().parents[3]
THESIS = REPO / ".." / "shared" / "seed" / "000_d2f6b5086d13806e.txt"
pytestmark = pytest.mark.skipif(not THESIS.exists(), reason="../shared thesis text not available")

# (table, thesis label, axle, parameter, unit factor to SI)
ROWS = [
    ("5-11", r"Front Spring Stiffness \(k _\{st\}\)\s+(\S+) N/m", "front", "k_s", 1.0),
    ("5-11", r"Front Damper Rate \(c _\{sf\}\)\s+(\S+) Ns/m", "front", "c_s", 1.0),
    ("5-11", r"Front Damper Top Mount Stiffness \(k _\{mf\}\)\s+(\S+) N/m", "front", "k_m", 1.0),
    ("5-11", r"Front Inerter Top Mount Stiffness \(k _\{m2f\}\)\s+(\S+) N/m", "front", "k_m2", 1.0),
    ("5-11", r"Front Inerter Top Mount Damping \(c _\{m2f\}\)\s+(\S+) Ns/m", "front", "c_m2", 1.0),
    ("5-11", r"Front Inerter Friction damping \(c _\{m3f\}\)\s+(\S+) Ns/m", "front", "c_m3", 1.0),
    ("5-11", r"Front Installation Stiffness \(k _\{if\}\)\s+(\S+) kN/m", "front", "k_i", 1e3),
    ("5-11", r"Rear Spring Stiffness \(k _\{sr\}\)\s+(\S+) N/m", "rear", "k_s", 1.0),
    ("5-11", r"Rear Damper Rate \(c _\{sr\}\)\s+(\S+) Ns/m", "rear", "c_s", 1.0),
    ("5-11", r"Rear Damper Top Mount Stiffness \(k _\{mr\}\)\s+(\S+) N/m", "rear", "k_m", 1.0),
    ("5-11", r"Rear Inerter Top Mount Stiffness \(k _\{m2r\}\)\s+(\S+) N/m", "rear", "k_m2", 1.0),
    ("5-11", r"Rear Inerter Top Mount Damping \(c _\{m2r\}\)\s+(\S+) Ns/m", "rear", "c_m2", 1.0),
    ("5-11", r"Rear Inerter Friction damping \(c _\{m3r\}\)\s+(\S+) Ns/m", "rear", "c_m3", 1.0),
    ("5-11", r"Rear Installation Stiffness \(k _\{ir\}\)\s+(\S+) kN/m", "rear", "k_i", 1e3),
]


def _spec():
    node, _ = load_yaml(REPO / "configs" / "rig" / "thesis_session.yaml")
    return load_session(node)


def test_suspension_values_are_table_5_11():
    text = THESIS.read_text(encoding="utf-8")
    spec = _spec()
    for table, pattern, axle, name, scale in ROWS:
        m = re.search(pattern, text)
        assert m, (table, pattern)
        assert spec.spec.values[axle][name] == pytest.approx(float(m.group(1)) * scale), (table, name)


def test_inertances_are_tables_5_11_to_5_15_and_car_is_table_5_7():
    text = THESIS.read_text(encoding="utf-8")
    front = [float(v) for v in re.findall(r"Front Inertance \(b _\{sf\}\)\s+(\S+) kg", text)]
    rear = [float(v) for v in re.findall(r"Rear Inertance \(b _\{sr\}\)\s+(\S+) kg", text)]
    assert len(front) == len(rear) == 5  # setups 1-5
    spec = _spec()
    for i in range(5):
        vals = spec.setups[f"setup{i + 1}"].values
        assert vals["front"]["b_s"] == pytest.approx(front[i]) and vals["rear"]["b_s"] == pytest.approx(
            rear[i]
        )
    assert not spec.setups["conventional"].inerter
    table = text[text.index("Table 5-6: Estimated parameters") : text.index("Table 5-7: Vehicle data")]
    for label, key, scale in (
        ("Sprung Mass", "sprung_mass", 1.0),
        ("Pitch Moment of Inertia", "pitch_inertia", 1.0),
        ("Roll Moment of Inertia", "roll_inertia", 1.0),
        ("Wheelbase", "wheelbase", 1e-3),
        ("Front Track", "track_front", 1e-3),
        ("Rear Track", "track_rear", 1e-3),
    ):
        m = re.search(re.escape(label) + r"[^\t]*\t(\S+)", table)
        assert spec.car[key] == pytest.approx(float(m.group(1)) * scale), label


def test_tyres_are_table_5_8():
    from inerter.model.tyres.vertical import tyre_preset

    spec = _spec()
    for ax in ("front", "rear"):
        assert spec.tyres[ax].as_dict() == pytest.approx(tyre_preset(f"thesis-table-5-8-{ax}").as_dict())
