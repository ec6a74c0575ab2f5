"""Per-run frequency responses of a rig session and the derived FRFs of chapter 4.5.5 per corner:
suspension force (eq. 4.14), wheel and unit dynamic stiffness (eq. 4.13), tyre deflection and
dynamic stiffness (eq. 4.16-4.19), ride heights (eq. 4.22), dynamic weight distribution
(eq. 4.23) and apparent mass (eq. 5.1).

Every corner's FRFs are estimated against that corner's own post
(:func:`inerter.solver.estimation.frf.run_frfs`), so the per-corner quantities and their weights
do not depend on the other posts' tracking.  Quantities combining corners (axle sums, body
motion, the refine model's phasing) need one common reference: ``RunFRF.channels`` holds each
channel against the FL post, the own-post FRF times the post's phasing ``X_c / X_FL``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from inerter.errors import InputError
from inerter.rig.format import CHANNELS, CORNERS, RigRun
from inerter.solver.estimation import derived as dv
from inerter.solver.estimation.frf import frf_whole_record
from inerter.solver.estimation.frf import run_frfs as corner_frfs
from inerter.solver.estimation.network_fit import inverse_variance_weight


@dataclass
class RunFRF:
    """FRFs of one run on a log grid: ``channels`` against the FL post, per-corner derived
    quantities and weights from each corner's own post (module docstring)."""

    run_id: str
    setup: str
    mode: str
    amplitude: float  # [m] at f_start
    f_start: float
    freq: np.ndarray  # (m,) [Hz]
    duration: float
    channels: dict  # quantity -> complex (4, m) against the FL post
    coherence: dict  # quantity -> (4, m) against the corner's own post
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
    post = np.asarray(sig["actuator_disp"], float)
    mu = np.asarray(unsprung_mass, float)[:, None]
    extra = {
        "susp_force": sig["pad_load"] - mu * sig["hub_acc"],  # eq. (4.14) in time
        "rel_acc": sig["hub_acc"] - sig["body_acc"],
    }
    outputs = tuple(q for q in CHANNELS if q != "actuator_disp")
    names = list(outputs) + list(extra)
    own = corner_frfs(
        run, fs, outputs=outputs, band=(lo, hi), extra=extra, points_per_decade=points_per_decade
    )  # each corner against its own post
    phasing = frf_whole_record(post[0], post, fs, (lo, hi), points_per_decade=points_per_decade)
    frf = own[names[0]]
    m = frf.freq.size
    own_h = {q: own[q].H for q in names} | {"actuator_disp": np.ones((4, m), complex)}
    ch = {q: h * phasing.H for q, h in own_h.items()}  # against the FL post
    co = {q: own[q].coherence for q in names} | {"actuator_disp": phasing.coherence}
    om = 2 * np.pi * frf.freq
    ir = np.asarray(installation_ratio, float)[:, None]
    x_rel = dv.displacement_from_acceleration(own_h["rel_acc"], om)
    x_unit = ir * own_h["strut_disp"]
    x_tyre = dv.tyre_deflection(own_h["actuator_disp"], own_h["hub_acc"], om)
    k_tyre = dv.tyre_dynamic_stiffness(own_h["pad_load"], x_tyre)
    kt, ct = dv.tyre_stiffness_damping(k_tyre, om)
    W = np.asarray(static_load, float)
    rh = dv.ride_height(ch["body_acc"], ch["actuator_disp"], om)
    der = {
        "susp_force": ch["susp_force"],  # against the FL post (body moments combine corners)
        "x_wheel": x_rel,
        "x_unit": x_unit,
        "k_wheel": dv.dynamic_stiffness(own_h["susp_force"], x_rel),  # eq. (4.13)
        "k_unit": dv.dynamic_stiffness(own_h["susp_force"], x_unit),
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
            q: np.where(np.isfinite(own[q].std), (own[q].std / np.abs(own[q].H)) ** 2, np.inf)
            for q in names
        }
    var["actuator_disp"] = np.zeros((4, m))  # own post against itself: exact
    wts = {
        "k_wheel": inverse_variance_weight([var["susp_force"], var["rel_acc"]]),
        "k_unit": inverse_variance_weight([var["susp_force"], var["strut_disp"]]),
        "k_tyre": inverse_variance_weight([var["pad_load"], var["hub_acc"], var["actuator_disp"]]),
    }
    # independent fraction of each grid point: its cell width over the record's resolution 1/T
    # (a grid denser than the DFT bins carries correlated noise; frf.bins counts the bins behind
    # H, which a cell narrower than the local model's degree + 1 bins shares with its neighbours)
    g = frf.freq
    edges = np.sqrt(g[1:] * g[:-1])
    width = np.diff(np.concatenate([[g[0] ** 2 / edges[0]], edges, [g[-1] ** 2 / edges[-1]]]))
    n_ind = np.minimum(1.0, width / (fs / run.n_samples))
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
