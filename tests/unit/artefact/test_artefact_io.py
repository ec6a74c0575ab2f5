"""Artefacts: atomic writes, provenance, refusal to overwrite, schema checks, tree round trip."""

import hashlib
import json

import h5py
import numpy as np
import pytest

from inerter import __version__
from inerter.artefact import read_artefact, read_tree, write_artefact, write_tree
from inerter.errors import InputError


def test_provenance_and_round_trip(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("a: 1\n")
    out = tmp_path / "o.h5"
    tree = {"x": np.arange(100.0), "name": "abc", "n": 3, "sub": {"y": np.ones((2, 3)), "z": 1.5},
            "labels": ["FL", "FR"]}
    write_artefact(out, "inerter-params/1", lambda h5: write_tree(h5.create_group("d"), tree),
                   config_text=cfg.read_text(), config_path=cfg, inputs=[cfg], seeds={"noise": 7},
                   command=["inerter", "estimate"])
    with read_artefact(out, "inerter-params/1") as h5:
        a = h5.attrs
        assert a["schema"] == "inerter-params/1"
        assert a["inerter_version"] == __version__
        assert a["config_sha256"] == hashlib.sha256(b"a: 1\n").hexdigest()
        assert json.loads(a["inputs"])[str(cfg)] == hashlib.sha256(b"a: 1\n").hexdigest()
        assert json.loads(a["seeds"]) == {"noise": 7}
        assert a["created_utc"].endswith("+00:00")
        back = read_tree(h5["d"])
    np.testing.assert_array_equal(back["x"], tree["x"])
    assert back["name"] == "abc" and back["n"] == 3 and back["sub"]["z"] == 1.5
    assert list(back["labels"]) == ["FL", "FR"]


def test_refuses_overwrite_and_leaves_no_partial(tmp_path):
    out = tmp_path / "o.h5"
    write_artefact(out, "inerter-lap/1", lambda h5: None)
    with pytest.raises(InputError, match="--force"):
        write_artefact(out, "inerter-lap/1", lambda h5: None)

    def boom(h5):
        h5.create_dataset("x", data=[1, 2])
        raise RuntimeError("fail mid-write")

    out2 = tmp_path / "p.h5"
    with pytest.raises(RuntimeError):
        write_artefact(out2, "inerter-lap/1", boom)
    assert not out2.exists()
    assert list(tmp_path.glob("*.tmp")) == []


def test_reader_refuses_unknown_and_wrong_schema(tmp_path):
    p = tmp_path / "x.h5"
    with h5py.File(p, "w") as h5:
        h5.attrs["schema"] = "inerter-params/99"
    with pytest.raises(InputError, match="unknown schema"):
        with read_artefact(p):
            pass
    q = tmp_path / "y.h5"
    write_artefact(q, "inerter-lap/1", lambda h5: None)
    with pytest.raises(InputError, match="expected inerter-params/1"):
        with read_artefact(q, "inerter-params/1"):
            pass
    r = tmp_path / "z.h5"
    r.write_text("not hdf5")
    with pytest.raises(InputError, match="not an HDF5 file"):
        with read_artefact(r):
            pass


def test_no_pickle_in_tree(tmp_path):
    out = tmp_path / "o.h5"
    write_artefact(out, "inerter-lap/1", lambda h5: write_tree(h5, {"meta": {"k": [1, 2]}}))
    with h5py.File(out) as h5:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                assert obj.dtype.kind != "O" or h5py.check_string_dtype(obj.dtype) is not None
        h5.visititems(visit)


def test_artefact_gets_umask_permissions(tmp_path):
    import os

    out = tmp_path / "perm.h5"
    write_artefact(out, "inerter-lap/1", lambda h5: None)
    umask = os.umask(0)
    os.umask(umask)
    assert (out.stat().st_mode & 0o777) == (0o666 & ~umask)
