"""The whole surrogate pipeline on DTLZ2: accuracy, front on the true model, kill-and-resume, Dask."""

import numpy as np
import pytest

from inerter.solver.optimiser.checkpoint import Checkpoint
from inerter.solver.optimiser.nsga import NsgaSettings
from inerter.solver.optimiser.pipeline import StudySettings, optimise_layout
from inerter.solver.optimiser.runner import EvaluationRunner

LO, HI = np.zeros(3), np.ones(3)


def dtlz2(X):
    """DTLZ2 (3 variables) shifted by +1 so relative errors are meaningful, plus a 4th reported
    value g, for a chunk X (k, 3) -> (k, 4); Pareto front: |f - 1| = 1, x3 = 0.5."""
    X = np.atleast_2d(np.asarray(X, float))
    g = (X[:, 2] - 0.5) ** 2
    a, b = 0.5 * np.pi * X[:, 0], 0.5 * np.pi * X[:, 1]
    f = (1 + g)[:, None] * np.column_stack([np.cos(a) * np.cos(b), np.cos(a) * np.sin(b), np.sin(a)])
    return np.column_stack([f + 1.0, g])


def settings():
    return StudySettings(
        doe_points=[25, 25, 35],
        validation_points=20,
        nsga=NsgaSettings(pop_size=20, generations=8, seed=4),
        sqp_maxiter=20,
        kriging_starts=2,
        seed=2,
    )


def run(runner, ckpt=None, name="dtlz", model=None):
    """optimise_layout on the 4-value test problem (``model`` defaults to dtlz2)."""
    return optimise_layout(
        name,
        dtlz2 if model is None else model,
        lambda x: x,
        n_values=4,
        targets=[0, 1, 2],
        design=(LO + 0.05, HI - 0.05),
        doe=(LO, HI),
        settings=settings(),
        runner=runner,
        ckpt=ckpt,
    )


@pytest.fixture(scope="module")
def reference():
    with EvaluationRunner("serial") as r:
        return run(r)


def test_front_on_true_model(reference):
    res = reference
    F = res["pareto_F_true"]
    assert res["pareto_ok"].all() and len(F) >= 5
    # DTLZ2 front |f - 1| = 1.  Most refined points lie within 1e-3 of it; a point near a corner
    # of the box, where 25-35 samples leave the surrogate a few % off, may stay 10-15 % away
    # (measured max 0.14 with 8 generations of 20), hence percentile plus a loose max.
    gap = np.abs(np.linalg.norm(F - 1.0, axis=1) - 1.0)
    assert np.percentile(gap, 75) < 0.01 and gap.max() < 0.25
    for acc in res["accuracy"]:  # smooth trigonometric objectives, 25-35 LHS points in 3-D
        assert acc["mean"] < 0.03
    # surrogate vs true on the final set: measured mean <= 1 %, max 7 % (the corner point)
    assert all(e["mean"] < 0.02 and e["max"] < 0.15 for e in res["pareto_error"])
    X = res["pareto_X"]
    assert np.all(X >= 0.05 - 1e-12) and np.all(X <= 0.95 + 1e-12)


class Killed(Exception):
    pass


def test_kill_and_resume_gives_same_result(tmp_path, reference, monkeypatch):
    path = tmp_path / "p.h5.partial"
    orig_record, orig_save = Checkpoint.record, Checkpoint.save_state
    count = {"n": 0}

    def dying_record(self, batch, o):
        orig_record(self, batch, o)
        count["n"] += 1
        if count["n"] == 3:  # killed in the middle of the DoE (3 chunks of 8 recorded)
            raise Killed()

    monkeypatch.setattr(Checkpoint, "record", dying_record)
    with pytest.raises(Killed), EvaluationRunner("serial") as r:
        run(r, Checkpoint(path, "fp"))
    monkeypatch.setattr(Checkpoint, "record", orig_record)

    def dying_save(self, name, tree):
        orig_save(self, name, tree)
        if name.endswith("nsga") and tree["generation"] == 3:  # killed inside NSGA-II
            raise Killed()

    monkeypatch.setattr(Checkpoint, "save_state", dying_save)
    calls = {"n": 0}

    def counted(X):
        calls["n"] += len(X)
        return dtlz2(X)

    with pytest.raises(Killed), EvaluationRunner("serial") as r:
        run(r, ckpt=Checkpoint(path, "fp", resume=True), name="dtlz", model=counted)
    assert calls["n"] == 25 + 35 - 24 + 20  # the rest of the DoE + the validation, nothing redone
    monkeypatch.setattr(Checkpoint, "save_state", orig_save)
    with EvaluationRunner("serial") as r:
        res = run(r, Checkpoint(path, "fp", resume=True))
    for key in ("doe_values", "nsga_X", "pareto_X", "pareto_F_surrogate", "pareto_F_true"):
        np.testing.assert_array_equal(res[key], reference[key])


def test_dask_local_cluster_same_numbers(reference):
    with EvaluationRunner("dask", workers=2, processes=False) as r:
        res = run(r)
    np.testing.assert_array_equal(res["pareto_F_true"], reference["pareto_F_true"])
    np.testing.assert_array_equal(res["doe_values"], reference["doe_values"])


def dtlz2_with_holes(X):
    """dtlz2, but points with x1 > 0.9 give NaN (a failed evaluation inside a chunk)."""
    V = dtlz2(X)
    V[np.atleast_2d(X)[:, 0] > 0.9] = np.nan
    return V


def test_failed_points_inside_a_chunk_are_dropped():
    with EvaluationRunner("serial") as r:
        res = run(r, name="holes", model=dtlz2_with_holes)
    bad = res["doe_X"][:, 0] > 0.9
    assert bad.any()
    np.testing.assert_array_equal(res["doe_ok"], ~bad)
    assert res["failed"]["doe"] == int(bad.sum())
    assert len(res["surrogates"][2]["y"]) == 35 - int(bad[25:].sum())  # J3 fit on its valid points


def always_nan(X):
    return np.full((len(np.atleast_2d(X)), 4), np.nan)


def test_every_evaluation_failed_is_analysis_error():
    from inerter.errors import AnalysisError

    with (
        pytest.raises(AnalysisError, match="every true-model DoE evaluation failed"),
        EvaluationRunner() as r,
    ):
        run(r, name="nan", model=always_nan)
