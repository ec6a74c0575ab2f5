"""Kriging surrogates (smt KRG), stored as plain data and rebuilt on load.

One :class:`KrigingSurrogate` per objective: ordinary Kriging with a constant
trend and Gaussian correlation, eq. (7.17)-(7.19).  Inputs are scaled to the
unit box of the DoE space before fitting.  smt's own save pickles the model,
so :meth:`KrigingSurrogate.to_tree` keeps only the training data and the fitted
correlation parameters theta; :meth:`KrigingSurrogate.from_tree` refits smt
KRG with ``hyper_opt="NoOp"`` at that theta, which reproduces the predictions
exactly (tested).
"""

from __future__ import annotations

import json

import numpy as np

from inerter.errors import AnalysisError
from inerter.solver.optimiser.runner import pin_threads


def _krg(theta0, hyper_opt: str, n_start: int, seed: int):
    from smt.surrogate_models import KRG

    return KRG(
        theta0=list(theta0),
        poly="constant",
        corr="squar_exp",
        hyper_opt=hyper_opt,
        n_start=n_start,
        print_global=False,
        seed=seed,
    )


class KrigingSurrogate:
    """A fitted Kriging model of one scalar objective over a box.

    Parameters
    ----------
    lower, upper : array (d,)
        The box the inputs are scaled from (the DoE space).
    """

    def __init__(self, lower, upper) -> None:
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        self.X = self.y = self.theta = None
        self._model = None

    def _scale(self, X) -> np.ndarray:
        return (np.atleast_2d(np.asarray(X, float)) - self.lower) / (self.upper - self.lower)

    def fit(self, X, y, *, n_start: int = 5, seed: int = 0) -> KrigingSurrogate:
        """Fit to samples ``X`` (n, d) [SI] and values ``y`` (n,), optimising theta (smt TNC)."""
        pin_threads()
        X = np.asarray(X, float)
        y = np.asarray(y, float).ravel()
        good = np.isfinite(y) & np.all(np.isfinite(X), axis=1)
        if good.sum() < X.shape[1] + 2:
            raise AnalysisError(f"only {int(good.sum())} valid samples for a {X.shape[1]}-D Kriging fit")
        self.X, self.y = X[good], y[good]
        m = _krg([1e-2] * X.shape[1], "TNC", n_start, seed)
        m.set_training_values(self._scale(self.X), self.y)
        try:
            m.train()
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise AnalysisError(f"Kriging fit failed: {exc}") from None
        self.theta = np.asarray(m.optimal_theta, float).copy()
        self._model = m
        return self

    def predict(self, X) -> np.ndarray:
        """Predicted values at ``X`` (n, d) -> (n,)."""
        return np.asarray(self._model.predict_values(self._scale(X)), float).ravel()

    def to_tree(self) -> dict:
        """Plain data for :func:`inerter.artefact.write_tree`: training data and theta."""
        return {
            "X": self.X,
            "y": self.y,
            "theta": self.theta,
            "lower": self.lower,
            "upper": self.upper,
            "model": json.dumps({"smt": "KRG", "poly": "constant", "corr": "squar_exp"}),
        }

    @classmethod
    def from_tree(cls, tree: dict) -> KrigingSurrogate:
        """Rebuild from :meth:`to_tree` data without re-optimising theta."""
        pin_threads()
        s = cls(tree["lower"], tree["upper"])
        s.X = np.asarray(tree["X"], float)
        s.y = np.asarray(tree["y"], float)
        s.theta = np.asarray(tree["theta"], float)
        m = _krg(s.theta, "NoOp", 1, 0)
        m.set_training_values(s._scale(s.X), s.y)
        m.train()
        s._model = m
        return s


def validation_errors(pred, true) -> dict:
    """Relative errors |pred - true| / |true| (Table 7-3): mean and max [-]."""
    pred, true = np.asarray(pred, float), np.asarray(true, float)
    ok = np.isfinite(pred) & np.isfinite(true) & (np.abs(true) > 0)
    rel = np.abs(pred[ok] - true[ok]) / np.abs(true[ok])
    if rel.size == 0:
        return {"mean": float("nan"), "max": float("nan"), "n": 0}
    return {"mean": float(rel.mean()), "max": float(rel.max()), "n": int(rel.size)}
