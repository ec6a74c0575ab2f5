"""Per-run frequency responses of a rig session: every channel against the FL post
(whole-record estimator of :mod:`inerter.solver.estimation.frf`) and the derived FRFs of
chapter 4.5.5 per corner: suspension force (eq. 4.14), wheel and unit dynamic stiffness
(eq. 4.13), tyre deflection and dynamic stiffness (eq. 4.16-4.19), ride heights (eq. 4.22),
dynamic weight distribution (eq. 4.23) and apparent mass (eq. 5.1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from inerter.errors import InputError
from inerter.rig.format import CHANNELS, CORNERS, RigRun
from inerter.solver.estimation import derived as dv
from inerter.solver.estimation.frf import frf_whole_record
from inerter.solver.estimation.network_fit import inverse_variance_weight


@dataclass
class RunFRF:
    """FRFs of one run on a log grid (all against the FL actuator displacement)."""

    run_id: str
    setup: str
    mode: str
    amplitude: float  # [m] at f_start
    f_start: float
    freq: np.ndarray  # (m,) [Hz]
    duration: float
    channels: dict  # quantity -> complex (4, m)
    coherence: dict  # quantity -> (4, m)
    derived: dict  # name -> complex (4, m) or (2, m) (axles) or (m,)
    weights: dict  # name -> (4, m) inverse relative variances (network_fit)
    n_independent: np.ndarray  # (m,) independent-point fraction of each grid point

    @property
    def omega(self) -> np.ndarray:
        return 2 * np.pi * self.freq

    def input_amplitude(self) -> np.ndarray:
        """Post displacement amplitude of the CPV sweep at each grid frequency [m] (eq. 4.12)."""
        return self.amplitude * self.f_start / self.freq


def run_frfs(
    run_id: str,
    run: RigRun,
    fs: float,
    unsprung_mass: np.ndarray,
    installation_ratio: np.ndarray,
    static_load: np.ndarray,
    band: tuple,
    points_per_decade: float = 40.0,
) -> RunFRF:
    """FRFs and derived FRFs of one run.

    Parameters
    ----------
    run_id : str
    run : RigRun
    fs : float
        Sample rate [Hz].
    unsprung_mass, installation_ratio, static_load : array (4,)
        [kg], [-], [N] per corner.
    band : (float, float)
        Grid band [Hz], clipped to the swept band.
    points_per_decade : float

    Returns
    -------
    RunFRF
    """
    sig = run.signals
    df = fs / run.n_samples
    lo = max(band[0], run.f_start_hz * 1.2, 5.0 * df)  # the estimator needs bins either side
    hi = min(band[1], run.f_end_hz * 0.9, fs / 2 - 5.0 * df)
    if not lo < hi / 1.5:
        raise InputError(
            f"run {run_id!r}: the FRF band {lo:.3g}-{hi:.3g} Hz is too narrow for a "
            f"{run.n_samples / fs:g} s record",
            field=f"/runs/{run_id}",
            expected="a longer record or a wider bands.frf",
        )
    ref = np.asarray(sig["actuator_disp"][0], float)
    mu = np.asarray(unsprung_mass, float)[:, None]
    force_t = sig["pad_load"] - mu * sig["hub_acc"]  # eq. (4.14) in time
    rel_t = sig["hub_acc"] - sig["body_acc"]
    stack = [sig[q] for q in CHANNELS] + [force_t, rel_t]
    names = list(CHANNELS) + ["susp_force", "rel_acc"]
    Y = np.concatenate(stack, axis=0)  # (4 * 8, n)
    frf = frf_whole_record(ref, Y, fs, (lo, hi), points_per_decade=points_per_decade)
    m = frf.freq.size
    H = frf.H.reshape(len(names), 4, m)
    C = frf.coherence.reshape(len(names), 4, m)
    S = frf.std.reshape(len(names), 4, m)
    ch = {q: H[i] for i, q in enumerate(names)}
    co = {q: C[i] for i, q in enumerate(names)}
    om = 2 * np.pi * frf.freq
    ir = np.asarray(installation_ratio, float)[:, None]
    x_rel = dv.displacement_from_acceleration(ch["rel_acc"], om)
    x_unit = ir * ch["strut_disp"]
    x_tyre = dv.tyre_deflection(ch["actuator_disp"], ch["hub_acc"], om)
    k_tyre = dv.tyre_dynamic_stiffness(ch["pad_load"], x_tyre)
    kt, ct = dv.tyre_stiffness_damping(k_tyre, om)
    W = np.asarray(static_load, float)
    rh = dv.ride_height(ch["body_acc"], ch["actuator_disp"], om)
    der = {
        "susp_force": ch["susp_force"],
        "x_wheel": x_rel,
        "x_unit": x_unit,
        "k_wheel": dv.dynamic_stiffness(ch["susp_force"], x_rel),  # eq. (4.13)
        "k_unit": dv.dynamic_stiffness(ch["susp_force"], x_unit),
        "x_tyre": x_tyre,
        "k_tyre": k_tyre,
        "k_t": kt,
        "c_t": ct,
        "ride_height": np.stack([rh[:2].mean(axis=0), rh[2:].mean(axis=0)]),  # eq. (4.22)
        "wdist_dyn": dv.dynamic_weight_distribution(
            ch["pad_load"][:2].sum(0), ch["pad_load"][2:].sum(0), W[:2].sum(), W[2:].sum()
        ),  # eq. (4.23)
        "apparent_mass": np.stack(
            [
                dv.apparent_mass(ch["susp_force"][:2].sum(0), ch["body_acc"][:2].mean(0)),
                dv.apparent_mass(ch["susp_force"][2:].sum(0), ch["body_acc"][2:].mean(0)),
            ]
        ),
    }
    with np.errstate(invalid="ignore", divide="ignore"):  # relative variance from the FRF's std
        var = {
            q: np.where(np.isfinite(S[i]), (S[i] / np.abs(H[i])) ** 2, np.inf) for i, q in enumerate(names)
        }
    wts = {
        "k_wheel": inverse_variance_weight([var["susp_force"], var["rel_acc"]]),
        "k_unit": inverse_variance_weight([var["susp_force"], var["strut_disp"]]),
        "k_tyre": inverse_variance_weight([var["pad_load"], var["hub_acc"], var["actuator_disp"]]),
    }
    # independent fraction of each grid point: cell width over the bins averaged (overlap at low f)
    g = frf.freq
    edges = np.sqrt(g[1:] * g[:-1])
    width = np.diff(np.concatenate([[g[0] ** 2 / edges[0]], edges, [g[-1] ** 2 / edges[-1]]]))
    df = fs / ref.size
    n_ind = np.minimum(1.0, width / (np.maximum(frf.bins, 1) * df))
    return RunFRF(
        run_id=run_id,
        setup=run.setup,
        mode=run.mode,
        amplitude=run.amplitude_m,
        f_start=run.f_start_hz,
        freq=g,
        duration=run.duration_s,
        channels=ch,
        coherence=co,
        derived=der,
        weights=wts,
        n_independent=n_ind,
    )


__all__ = ["CORNERS", "RunFRF", "run_frfs"]
