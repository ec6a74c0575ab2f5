"""The lap's plots (fig. 6-24 .. 6-33): the tyre-load response with the linearised lap model."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.figure
import numpy as np

from inerter.solver.ocp.lap import LapResult
from inerter.solver.ocp.lap_plots import plot_lap


def _lap(load_frf=None, rough=True):
    n = 6000
    t = np.arange(n) / 200.0
    z = np.random.default_rng(1).normal(0.0, 1e-3, n) if rough else np.zeros(n)
    hist = {"s": 40.0 * t, "v": np.full(n, 40.0), "t": t, "zr_f": z, "zr_r": np.roll(z, 5),
            "fz_f": 3000.0 + 2e5 * z, "fz_r": 3500.0 + 2e5 * np.roll(z, 5)}
    return LapResult("mloa", float(t[-1]), True, 1.0, np.array([0.0, hist["s"][-1]]),
                     np.array([t[-1]]), hist, load_frf=load_frf)


def _labels(monkeypatch, res, tmp_path, name="tyre_loads.png"):
    seen = {}
    orig = matplotlib.figure.Figure.savefig

    def record(fig, path, *a, **k):
        seen[str(path).rsplit("/", 1)[-1]] = [ln.get_label() for ax in fig.axes for ln in ax.get_lines()]
        return orig(fig, path, *a, **k)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", record)
    files = plot_lap(res, tmp_path)
    assert all(p.stat().st_size > 1000 for p in files)
    return seen[name]


def test_tyre_load_plot_overlays_the_linearised_frfs(monkeypatch, tmp_path):
    f = np.linspace(1.0, 30.0, 146)
    frf = {"freq_hz": f, "vertical": np.ones((f.size, 2)) * 1e5, "full": np.ones((f.size, 2)) * 2e5}
    with_lin = _labels(monkeypatch, _lap(frf), tmp_path / "a")
    assert sum("linearised" in x for x in with_lin) == 4          # ride modes and full car, f and r
    without = _labels(monkeypatch, _lap(None), tmp_path / "b")
    assert not any("linearised" in x for x in without)
    smooth = _labels(monkeypatch, _lap(frf, rough=False), tmp_path / "c")   # a load PSD: no FRFs
    assert not any("linearised" in x for x in smooth)


def test_ggv_plot_draws_the_band_while_braking(monkeypatch, tmp_path):
    from lap_cars import simple_car

    from inerter.model.vehicle.envelope import compute_ggv

    g = compute_ggv(simple_car(cl_a=4.0, balance=0.0), v_max=70.0, trail_braking=True)
    n = 200
    hist = {"s": np.linspace(0.0, 2000.0, n), "v": np.linspace(20.0, 60.0, n), "t": np.linspace(0.0, 50.0, n),
            "ax": np.zeros(n), "ay": np.full(n, 10.0)}
    res = LapResult("qss", 50.0, True, 0.1, np.array([0.0, 2000.0]), np.array([50.0]), hist, ggv=g.tables())
    assert "while braking" in _labels(monkeypatch, res, tmp_path, "ggv.png")
    plain = LapResult("qss", 50.0, True, 0.1, np.array([0.0, 2000.0]), np.array([50.0]), hist,
                      ggv=compute_ggv(simple_car(), v_max=70.0).tables())
    assert "while braking" not in _labels(monkeypatch, plain, tmp_path / "plain", "ggv.png")
