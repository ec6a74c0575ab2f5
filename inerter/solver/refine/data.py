"""Per-run measured FRFs in the form the refine fits use (from the estimate's run FRFs)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from inerter.solver.estimation.run_frfs import RunFRF

#: channels the model predicts and the fits compare (metric of each in validation.metrics)
CHANNELS = ("body_acc", "hub_acc", "pad_load", "strut_disp")
#: channels of the headline error (the magnitudes the thesis scores, Table 5-21)
SCORED = ("body_acc", "hub_acc", "pad_load")


@dataclass
class RunData:
    """One run: measured FRFs (4, m) against the FL post, their eq. 5.11/5.12 normalisation,
    and the measured amplitudes the describing functions are evaluated at."""

    run_id: str
    setup: str
    mode: str
    amplitude: float
    freq: np.ndarray  # (m,) [Hz]
    post: np.ndarray  # (4, m) measured post displacement FRFs (phasing)
    H: dict  # channel -> complex (4, m)
    norm: dict  # channel -> (4, m): |H_sim - H_exp| * norm is the eq. 5.11/5.12 summand [-]
    tyre_defl_amp: np.ndarray  # (4, m) [m]
    wheel_vel_amp: np.ndarray  # (4, m) relative wheel velocity amplitude [m/s]
    n_independent: float  # independent frequency points of the grid
    noise: dict | None = None  # channel -> (4, m): expected eq. 5.11/5.12 summand of measurement noise [%]

    @property
    def omega(self) -> np.ndarray:
        return 2 * np.pi * self.freq


def measurement_noise(run, fs: float, fr: RunFRF, stride: int = 1) -> dict:
    """Standard error of each channel's FRF (the estimator's calibrated ``std``) on the grid of
    ``fr`` [unit per m], from :func:`inerter.solver.estimation.frf.frf_whole_record`."""
    from inerter.solver.estimation.frf import frf_whole_record

    ref = np.asarray(run.signals["actuator_disp"][0], float)
    Y = np.concatenate([np.asarray(run.signals[q], float) for q in CHANNELS + ("actuator_disp", "pad_acc")])
    band = (float(fr.freq[0]) * (1 - 1e-9), float(fr.freq[-1]) * (1 + 1e-9))
    ppd = (fr.freq.size - 1) / np.log10(fr.freq[-1] / fr.freq[0])
    res = frf_whole_record(ref, Y, fs, band, points_per_decade=float(np.round(ppd, 6)))
    if res.freq.size != fr.freq.size or not np.allclose(res.freq, fr.freq, rtol=1e-6):
        res_std = np.stack([np.interp(fr.freq, res.freq, s) for s in res.std.reshape(-1, res.freq.size)])
    else:
        res_std = res.std.reshape(-1, fr.freq.size)
    std = res_std.reshape(len(CHANNELS) + 2, 4, fr.freq.size)
    k = slice(None, None, max(1, int(stride)))
    return {q: std[i][:, k] for i, q in enumerate(CHANNELS)}


def from_run_frf(fr: RunFRF, static_load: np.ndarray, stride: int = 1, std: dict | None = None) -> RunData:
    """Build :class:`RunData` from :func:`inerter.solver.estimation.run_frfs.run_frfs` output.

    ``stride`` keeps every n-th grid point (a coarser grid for faster fits).
    """
    k = slice(None, None, max(1, int(stride)))
    x_in = fr.input_amplitude()[k]
    om = fr.omega[k]
    ch = {q: v[:, k] for q, v in fr.channels.items()}
    der = {q: fr.derived[q][:, k] for q in ("x_tyre", "x_wheel")}
    norm = {
        "body_acc": 1.0 / np.abs(ch["pad_acc"]),
        "hub_acc": 1.0 / np.abs(ch["pad_acc"]),  # eq. (5.11)
        "pad_load": np.broadcast_to(
            x_in / np.asarray(static_load, float)[:, None], (4, om.size)
        ),  # eq. (5.12)
        "strut_disp": 1.0 / np.abs(ch["actuator_disp"]),
    }
    return RunData(
        run_id=fr.run_id,
        setup=fr.setup,
        mode=fr.mode,
        amplitude=fr.amplitude,
        freq=fr.freq[k],
        post=ch["actuator_disp"],
        H={q: ch[q] for q in CHANNELS},
        norm=norm,
        tyre_defl_amp=np.abs(der["x_tyre"]) * x_in,
        wheel_vel_amp=om * np.abs(der["x_wheel"]) * x_in,
        n_independent=float(min(np.sum(fr.n_independent), om.size)),
        noise=None if std is None else {q: 100.0 * std[q] * norm[q] for q in CHANNELS},
    )


def pointwise(run: RunData, pred: dict, channels=CHANNELS) -> dict:
    """eq. (5.11)/(5.12) summands [%] per channel, (4, m)."""
    return {q: 100.0 * np.abs(pred[q] - run.H[q]) * run.norm[q] for q in channels}


def run_error(run: RunData, pred: dict, channels=SCORED) -> float:
    """Mean error of the run over ``channels`` and corners [%]."""
    p = pointwise(run, pred, channels)
    return float(np.mean([v.mean() for v in p.values()]))
