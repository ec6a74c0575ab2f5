"""Where does the residual live?  Band, channel, amplitude, setup and mode dependence.

Inputs are the measured runs and a fitted model's predictions; everything is in the
eq. (5.11)/(5.12) units [%] so the numbers compare across channels.

* bands: below the geometric mean of body and hub modes ("body"), up to 1.5x the hub mode
  ("hub"), above ("above"); the modes are read off the measurement (peaks of body and hub
  acceleration over input acceleration in heave runs);
* noise floor: the mean modulus of the measurement error implied by the FRF estimator's
  standard error (else the metric between each measured FRF and its 5-point running median);
* amplitude dependence: runs of one setup and mode at different amplitudes should have the
  same FRF if the car is linear; the mean metric between their measured FRFs over the noise
  floor of the pair (>> 1: a nonlinearity no linear element explains);
* setup dependence: correlation over runs with inerters between residual and inertance;
* mode dependence: mean residual per mode.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import median_filter

from inerter.solver.refine.data import CHANNELS, pointwise

AMPLITUDE_RATIO_MIN = 1.2  # pairs closer than this in amplitude are not compared


def _smooth_scatter(run) -> dict:
    if run.noise is not None:  # the FRF estimator's standard error (E|e| = sqrt(pi)/2 sigma)
        return {q: 0.886 * run.noise[q] for q in CHANNELS}
    out = {}
    for q in CHANNELS:
        h = run.H[q]
        sm = median_filter(h.real, size=(1, 5), mode="nearest") + 1j * median_filter(
            h.imag, size=(1, 5), mode="nearest"
        )
        out[q] = 100.0 * np.abs(h - sm) * run.norm[q]
    return out


def modes(runs: list) -> tuple:
    """Body and hub mode frequencies [Hz] read off the measured heave (else any) runs."""
    sel = [r for r in runs if r.mode == "heave"] or runs
    fb, fh = [], []
    for r in sel:
        gain_b = np.abs(r.H["body_acc"]).mean(0) * r.norm["body_acc"].mean(0)
        gain_h = np.abs(r.H["hub_acc"]).mean(0) * r.norm["hub_acc"].mean(0)
        ib = int(np.argmax(gain_b))
        fb.append(r.freq[ib])
        above = r.freq > 2.0 * r.freq[ib]
        fh.append(r.freq[above][np.argmax(gain_h[above])] if above.any() else r.freq[-1])
    return float(np.median(fb)), float(np.median(fh))


def diagnose(model, runs: list, preds: list) -> dict:
    """Diagnosis of the residual of ``preds`` (one per run, from :func:`.kernel.predict`).

    Returns
    -------
    dict
        ``summary`` (scalars the effects cite as evidence), ``bands_hz``, ``by_channel``,
        ``by_band``, ``by_mode``, ``amplitude_pairs``, ``setup``, ``structured`` (band x channel
        cells whose residual exceeds 3x the noise floor).
    """
    fb, fh = modes(runs)
    edges = {
        "body": (0.0, np.sqrt(fb * fh)),
        "hub": (np.sqrt(fb * fh), 1.5 * fh),
        "above": (1.5 * fh, np.inf),
    }
    pw = [pointwise(r, p) for r, p in zip(runs, preds, strict=True)]
    noise = [_smooth_scatter(r) for r in runs]
    tot = {q: 0.0 for q in CHANNELS}
    band_tot = {b: 0.0 for b in edges}
    cell = {(b, q): [0.0, 0.0, 0] for b in edges for q in CHANNELS}
    for r, e, nz in zip(runs, pw, noise, strict=True):
        for q in CHANNELS:
            tot[q] += e[q].sum()
            for b, (lo, hi) in edges.items():
                sel = (r.freq >= lo) & (r.freq < hi)
                band_tot[b] += e[q][:, sel].sum()
                c = cell[(b, q)]
                c[0] += e[q][:, sel].sum()
                c[1] += nz[q][:, sel].sum()
                c[2] += e[q][:, sel].size
    grand = sum(tot.values()) or 1.0
    by_channel = {q: tot[q] / grand for q in CHANNELS}
    by_band = {b: band_tot[b] / grand for b in edges}
    structured = []
    for (b, q), (es, ns, n) in cell.items():
        if n and es > 3.0 * max(ns, 1e-12) and es / n > 0.2:
            structured.append({"band": b, "channel": q, "error": es / n, "noise": ns / n})
    # amplitude dependence
    pairs = []
    groups: dict = {}
    for j, r in enumerate(runs):
        groups.setdefault((r.setup, r.mode), []).append(j)
    for (setup, mode), idx in groups.items():
        for i1 in idx:
            for i2 in idx:
                r1, r2 = runs[i1], runs[i2]
                if r2.amplitude < AMPLITUDE_RATIO_MIN * r1.amplitude or r1.freq.size != r2.freq.size:
                    continue
                diff, nf = [], []
                for q in CHANNELS:
                    diff.append((100.0 * np.abs(r1.H[q] - r2.H[q]) * r1.norm[q]).mean())
                    nf.append(np.hypot(noise[i1][q].mean(), noise[i2][q].mean()))
                ratio = float(np.mean(diff) / max(np.mean(nf), 1e-12))
                pairs.append(
                    {
                        "setup": setup,
                        "mode": mode,
                        "runs": [r1.run_id, r2.run_id],
                        "amplitudes_m": [r1.amplitude, r2.amplitude],
                        "difference": float(np.mean(diff)),
                        "ratio_to_noise": ratio,
                    }
                )
    amp_dep = max([p["ratio_to_noise"] for p in pairs], default=None)
    # setup dependence: residual vs inertance over runs with inerters
    b_name = model.inertance_names()
    run_err = np.array([np.mean([e[q].mean() for q in ("body_acc", "hub_acc", "pad_load")]) for e in pw])
    binr = np.array(
        [sum(model.values(r.setup, ax).get(b, 0.0) for ax in ("front", "rear") for b in b_name) for r in runs]
    )
    fitted = np.array([bool(model.fitted.get(r.setup)) for r in runs])
    setup_dep = None
    if fitted.sum() >= 2 and np.ptp(binr[fitted]) > 0:
        setup_dep = float(np.corrcoef(binr[fitted], run_err[fitted])[0, 1])
    by_mode = {}
    for r, e in zip(runs, run_err, strict=True):
        by_mode.setdefault(r.mode, []).append(float(e))
    # body-acceleration residual peak (narrow-band structure)
    acc = None
    for r, e in zip(runs, pw, strict=True):
        if acc is None or acc[0].size != r.freq.size:
            acc = (np.zeros(r.freq.size), r.freq)
        acc[0][:] += e["body_acc"].mean(0)
    peak = float(acc[1][int(np.argmax(acc[0]))]) if acc is not None else None
    summary = {
        "body_mode_hz": fb,
        "hub_mode_hz": fh,
        "share_body": by_band["body"],
        "share_hub": by_band["hub"],
        "share_above_hub": by_band["above"],
        "share_body_acc": by_channel["body_acc"],
        "amplitude_dependence": amp_dep,
        "setup_dependence": setup_dep,
        "body_residual_peak_hz": peak,
        "mean_error": float(run_err.mean()),
    }
    return {
        "summary": summary,
        "bands_hz": {b: [lo, hi if np.isfinite(hi) else None] for b, (lo, hi) in edges.items()},
        "by_channel": by_channel,
        "by_band": by_band,
        "by_mode": {k: float(np.mean(v)) for k, v in by_mode.items()},
        "amplitude_pairs": pairs,
        "setup": {"correlation_with_inertance": setup_dep},
        "structured": structured,
    }
