"""Drivers of :func:`~inerter.model.ride.simulate.march`: step by step, or parareal segments.

Step by step, rows are the batch and inputs are prepared in chunks.  For a long run of a
few designs the per-step cost is pure interpreter overhead, so the record is cut into P
segments marched side by side (rows = batch x P).  Parareal (Lions, Maday & Turinici
2001) stitches them: with the exact linear map ``Phi^L`` as coarse propagator,

    X_{j+1}^{new} = F(X_j^{old}) + Phi^L (X_j^{new} - X_j^{old}),

where F is the fine (nonlinear) march over a segment.  For linear tyres F - Phi^L is
independent of the start state and one correction is exact; with nonlinear tyres the
iteration converges at the rate the correction's sensitivity to the start state
decays.  It stops when no segment start moves by more than ``tol`` times that state's
largest magnitude; after P iterations it is exact by construction, and if it has not
converged after ``MAX_ITER`` it falls back to step by step.
"""

from __future__ import annotations

import numpy as np

from inerter.model.ride.simulate import CHUNK, Stepper, march

MAX_ITER = 25
MIN_SEGMENT = 250  # steps
TARGET_ROWS = 128


def auto_segments(B: int, N: int) -> int:
    """Number of parareal segments for a batch of ``B`` runs of ``N`` steps (1: step by step)."""
    if B >= TARGET_ROWS // 4 or N < 4 * MIN_SEGMENT:
        return 1
    return int(max(1, min(TARGET_ROWS // B, N // MIN_SEGMENT)))


def _pad(ur: np.ndarray, n: int) -> np.ndarray:
    """``ur`` extended to ``n`` samples by holding the last one (steps past the end are discarded)."""
    if ur.shape[1] >= n:
        return ur[:, :n]
    return np.concatenate([ur, np.repeat(ur[:, -1:], n - ur.shape[1], axis=1)], axis=1)


def run_sequential(step: Stepper, ur: np.ndarray, sink) -> None:
    """March all rows step by step; ``sink(k0, Xs, fs)`` receives each chunk (time-major)."""
    B, N = step.model.B, ur.shape[1]
    X = np.zeros((B, 1, step.n))
    fprev = np.zeros((B, 1, step.nt))
    y = step.y0(X[:, 0], ur[:, 0])[:, None]
    static = step.bank.static[:, None]
    for k0 in range(0, N, CHUNK):
        L = min(CHUNK, N - k0)
        V = step.inputs(_pad(ur[:, k0:], L + 1))[:, :, None]  # (L, B, 1, m)
        Xs, fs = np.empty((L, B, 1, step.n)), np.empty((L, B, 1, step.nt))
        X, fprev, y = march(step, V, static, X, fprev, y, Xs, fs)
        sink(k0, Xs[:, :, 0], fs[:, :, 0])


def run_parareal(step: Stepper, ur: np.ndarray, P: int, tol: float, sink) -> int:
    """Parareal over ``P`` segments (see the module docstring).

    Returns the number of fine passes, 0 if it did not converge (nothing was sunk)."""
    B, N = step.model.B, ur.shape[1]
    n, nt = step.n, step.nt
    L = -(-N // P)
    seg = _pad(ur, P * L + 1)
    idx = np.arange(P)[:, None] * L + np.arange(L + 1)[None, :]
    useg = seg[:, idx]  # (B or 1, P, L+1, 2nr)
    V = np.stack([step.inputs(useg[:, j]) for j in range(P)], axis=2)  # (L, B, P, m)
    static = step.bank.static[:, None]
    PhiL = np.linalg.matrix_power(step.Phi, L)
    Xst = np.zeros((B, P, n))
    fst = np.zeros((B, P, nt))
    Xs, fs = np.empty((L, B, P, n)), np.empty((L, B, P, nt))
    y0u = np.einsum("bij,bpj->bpi", step.Dyr, np.broadcast_to(useg[:, :, 0], (B, P, useg.shape[-1])))
    scale = None
    for it in range(1, min(MAX_ITER, P) + 1):
        y0 = np.einsum("bij,bpj->bpi", step.sys.Cy, Xst) + y0u
        Xend, flast, _ = march(step, V, static, Xst, fst, y0, Xs, fs)
        new = np.zeros_like(Xst)
        fnew = np.zeros_like(fst)
        for j in range(P - 1):  # sequential coarse correction
            new[:, j + 1] = Xend[:, j] + np.einsum("bij,bj->bi", PhiL, new[:, j] - Xst[:, j])
            fnew[:, j + 1] = flast[:, j]
        if scale is None:  # per-state magnitude from the first pass, floored (units differ)
            scale = np.abs(Xs).max(axis=(0, 2))[:, None, :]
            scale = np.maximum(scale, 1e-8 * scale.max(axis=2, keepdims=True)) + 1e-300
        change = np.max(np.abs(new - Xst) / scale) if P > 1 else 0.0
        Xst, fst = new, fnew
        if change <= tol:
            Xs_t = np.moveaxis(Xs, 2, 0).reshape(P * L, B, n)[:N]  # segments back in time order
            fs_t = np.moveaxis(fs, 2, 0).reshape(P * L, B, nt)[:N]
            for k0 in range(0, N, CHUNK):
                sink(k0, Xs_t[k0 : k0 + CHUNK], fs_t[k0 : k0 + CHUNK])
            return it
    return 0


def run_segmented(step: Stepper, ur: np.ndarray, segments: int | None, tol: float, sink) -> tuple:
    """Run with ``segments`` (None: :func:`auto_segments`).

    Returns (segments used, fine passes): (1, 1) when marched step by step."""
    B, N = step.model.B, ur.shape[1]
    P = auto_segments(B, N) if segments is None else max(1, min(int(segments), N // 2 or 1))
    if P > 1:
        it = run_parareal(step, ur, P, tol, sink)
        if it:
            return P, it
    run_sequential(step, ur, sink)
    return 1, 1


__all__ = ["auto_segments", "run_parareal", "run_segmented", "run_sequential"]
