"""Sprung submass and digressive damper in car parameter sets: YAML, ranges, HDF5 round trip."""

from pathlib import Path

import h5py
import numpy as np
import pytest

from inerter.artefact import read_tree, write_tree
from inerter.errors import InputError
from inerter.parameters import CORNERS, CarParameters
from inerter.parameters.car import DigressiveDamper, SprungSubmass

ROOT = Path(__file__).resolve().parents[3]
THESIS_CAR = ROOT / "configs" / "cars" / "thesis_test_car.yaml"

EFFECTS = """
sprung_submass: {mass: 12 kg, stiffness: 110 N/mm, damping: 400 N*s/m, x: 200 mm, y: -50 mm}
"""


def _car_text(extra: str = EFFECTS, digressive: str = "{c_low: 1.2 N*s/mm, v_knee: 100 mm/s, c_high: 600}"):
    text = THESIS_CAR.read_text()
    # per-axle digressive law on the rear axle (the YAML's axles.rear mapping)
    text = text.replace("  rear:\n", f"  rear:\n    digressive: {digressive}\n", 1)
    return text + extra


def _load(tmp_path, **kw) -> CarParameters:
    p = tmp_path / "car.yaml"
    p.write_text(_car_text(**kw))
    return CarParameters.load(p)


def test_yaml_units_and_defaults(tmp_path):
    car = _load(tmp_path)
    sub = car.sprung_submass
    assert (sub.mass, sub.stiffness, sub.damping) == (12.0, pytest.approx(1.1e5), 400.0)
    assert (sub.x, sub.y) == (pytest.approx(0.2), pytest.approx(-0.05))
    for cn in ("RL", "RR"):
        d = car.corners[cn].digressive
        assert (d.c_low, d.v_knee, d.c_high) == (pytest.approx(1200.0), pytest.approx(0.1), 600.0)
    assert car.corners["FL"].digressive is None
    # the submass is part of the sprung mass: static loads do not change
    plain = CarParameters.load(THESIS_CAR)
    np.testing.assert_allclose(car.static_loads(), plain.static_loads(), rtol=1e-13)


def test_body_mass_matrix_is_declared_minus_locked_submass(tmp_path):
    car = _load(tmp_path)
    Mb = car.body_mass_matrix()
    t = np.array([1.0, 0.2, -0.05])
    np.testing.assert_allclose(Mb + 12.0 * np.outer(t, t), np.diag([250.0, 30.5, 28.0]), rtol=1e-13)


@pytest.mark.parametrize(
    "extra, digressive, field",
    [
        ("sprung_submass: {mass: 12 kg, stiffness: 100000, damping: 10, z: 1}", None, "sprung_submass.z"),
        ("sprung_submass: {mass: 0 kg, stiffness: 100000, damping: 10}", None, "sprung_submass.mass"),
        ("sprung_submass: {mass: 12 kg, stiffness: 100000, damping: -1}", None, "sprung_submass.damping"),
        ("", "{c_low: 1200, v_knee: 0, c_high: 600}", "axles.rear.digressive.v_knee"),
        ("", "{c_low: 1200, v_knee: 0.1, c_high: 600, c_mid: 3}", "axles.rear.digressive.c_mid"),
        ("", "{c_low: 1200, v_knee: 0.1}", "axles.rear.digressive.c_high"),
    ],
)
def test_bad_effect_keys_name_the_field(tmp_path, extra, digressive, field):
    kw = {"extra": extra}
    if digressive is not None:
        kw["digressive"] = digressive
    with pytest.raises(InputError) as exc:
        _load(tmp_path, **kw)
    assert exc.value.field == field and "car.yaml" in str(exc.value)


def test_submass_heavier_than_body_rejected():
    car = CarParameters.load(THESIS_CAR)
    with pytest.raises(InputError) as exc:
        car.replace(sprung_submass=SprungSubmass(260.0, 1e5, 100.0))
    assert exc.value.field == "sprung_submass"
    with pytest.raises(InputError) as exc:  # m x^2 > I_pitch: 20 kg at 1.3 m holds 33.8 kg m^2
        car.replace(sprung_submass=SprungSubmass(20.0, 1e5, 100.0, x=1.3))
    assert exc.value.field == "sprung_submass"


def test_hdf5_round_trip_with_batched_effects(tmp_path):
    car = _load(tmp_path)
    sub = SprungSubmass(np.array([10.0, 12.0]), 1.1e5, 400.0, 0.2, 0.0)
    corners = dict(car.corners)
    corners["FL"] = car.corners["FL"].__class__(
        **{**car.corners["FL"].__dict__, "digressive": DigressiveDamper(np.array([1e3, 2e3]), 0.1, 500.0)}
    )
    batch = car.replace(sprung_submass=sub, corners=corners)
    assert batch.batch_size == 2
    with h5py.File(tmp_path / "c.h5", "w") as h5:
        write_tree(h5.create_group("car"), batch.to_tree())
    with h5py.File(tmp_path / "c.h5", "r") as h5:
        back = CarParameters.from_tree(read_tree(h5["car"]))
    np.testing.assert_array_equal(back.sprung_submass.mass, [10.0, 12.0])
    np.testing.assert_array_equal(back.corners["FL"].digressive.c_low, [1e3, 2e3])
    assert back.corners["RR"].digressive == car.corners["RR"].digressive
    for cn in ("FR",):
        assert back.corners[cn].digressive is None
    # trees of older files (no effect keys) still read, without the effects
    tree = CarParameters.load(THESIS_CAR).to_tree()
    plain = CarParameters.from_tree(tree)
    assert plain.sprung_submass is None and all(plain.corners[c].digressive is None for c in CORNERS)


def test_unknown_tree_key_of_an_effect_is_input_error():
    tree = CarParameters.load(THESIS_CAR).replace(sprung_submass=SprungSubmass(10.0, 1e5, 1.0)).to_tree()
    tree["sprung_submass"]["zeta"] = 0.1
    with pytest.raises(InputError) as exc:
        CarParameters.from_tree(tree, file="x.h5")
    assert exc.value.field == "car.sprung_submass" and "zeta" in exc.value.message
