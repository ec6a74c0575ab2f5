"""Checkpoint: evaluations and plain-data states survive a reopen; foreign checkpoints are refused."""

import numpy as np
import pytest

from inerter.errors import InputError
from inerter.solver.optimiser.checkpoint import Checkpoint, partial_path, rng_from_json, rng_state_json
from inerter.solver.optimiser.runner import Outcome


def test_partial_path():
    assert partial_path("out/p.h5").name == "p.h5.partial"


def test_record_and_resume(tmp_path):
    p = tmp_path / "x.h5.partial"
    ck = Checkpoint(p, "fp1")
    ck.record("a/doe", Outcome(3, True, np.array([1.0, 2.0])))
    ck.record("a/doe", Outcome(0, False, None, "boom", 2))
    ck.save_state("a/nsga", {"X": np.eye(2), "generation": 4, "rng": "{}"})
    ck2 = Checkpoint(p, "fp1", resume=True)
    outs = ck2.outcomes("a/doe")
    assert set(outs) == {0, 3}
    np.testing.assert_array_equal(outs[3].value, [1.0, 2.0])
    assert not outs[0].ok and outs[0].error == "boom" and outs[0].attempts == 2
    st = ck2.load_state("a/nsga")
    np.testing.assert_array_equal(st["X"], np.eye(2))
    assert st["generation"] == 4
    assert ck2.load_state("missing") is None and ck2.outcomes("none") == {}


def test_fingerprint_mismatch_refused(tmp_path):
    p = tmp_path / "x.h5.partial"
    Checkpoint(p, "fp1")
    with pytest.raises(InputError, match="another config"):
        Checkpoint(p, "fp2", resume=True)


def test_without_resume_starts_over(tmp_path):
    p = tmp_path / "x.h5.partial"
    Checkpoint(p, "fp1").record("b", Outcome(0, True, 1.0))
    assert Checkpoint(p, "fp1").outcomes("b") == {}


def test_rng_state_round_trip():
    rng = np.random.default_rng(5)
    rng.random(7)
    clone = rng_from_json(rng_state_json(rng))
    np.testing.assert_array_equal(clone.random(5), rng.random(5))
