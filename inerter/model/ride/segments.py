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
WINDOW = 65536  # steps per parareal window (memory bound: inputs and states of a window)
MIN_SEGMENT = 250  # steps
TARGET_ROWS = 128
MIN_SEGMENTS = 16


def auto_segments(B: int, N: int) -> int:
    """Number of parareal segments for a batch of ``B`` runs of ``N`` steps (1: step by step).

    Parareal costs about 5 fine passes, so it pays only with at least ``MIN_SEGMENTS``
    segments of at least ``MIN_SEGMENT`` steps (a few designs, long runs)."""
    P = min(TARGET_ROWS // B, N // MIN_SEGMENT)
    return int(P) if P >= MIN_SEGMENTS else 1


def _pad(ur: np.ndarray, n: int) -> np.ndarray:
    """``ur`` extended to ``n`` samples by holding the last one (steps past the end are discarded)."""
    if ur.shape[1] >= n:
        return ur[:, :n]
    return np.concatenate([ur, np.repeat(ur[:, -1:], n - ur.shape[1], axis=1)], axis=1)


def run_sequential(step: Stepper, ur: np.ndarray, sink, k_off: int = 0, X0=None, f0=None) -> None:
    """March all rows step by step from state ``X0`` (B, n) and last correction ``f0``
    (default: rest); ``sink(k_off + k0, Xs, fs)`` receives each chunk (time-major)."""
    B, N = step.model.B, ur.shape[1]
    X = np.zeros((B, 1, step.n)) if X0 is None else X0[:, None].copy()
    fprev = np.zeros((B, 1, step.nt)) if f0 is None else f0[:, None].copy()
    y = step.y0(X[:, 0], ur[:, 0])[:, None]
    static = step.bank.static[:, None]
    for k0 in range(0, N, CHUNK):
        L = min(CHUNK, N - k0)
        V = step.inputs(_pad(ur[:, k0:], L + 1))[:, :, None]  # (L, B, 1, m)
        Xs, fs = np.empty((L, B, 1, step.n)), np.empty((L, B, 1, step.nt))
        X, fprev, y = march(step, V, static, X, fprev, y, Xs, fs)
        sink(k_off + k0, Xs[:, :, 0], fs[:, :, 0])


def run_parareal(step: Stepper, ur: np.ndarray, N: int, P: int, tol: float, sink, k_off: int, X0, f0):
    """Parareal over ``P`` segments of steps ``k_off .. k_off + N`` (module docstring).

    ``ur`` holds the window's inputs (at least N + 1 samples, or N at the record's end),
    ``X0`` (B, n) and ``f0`` (B, nt) the state and last correction at its start.  Returns
    (fine passes, X, f) with the state and correction after the window's last step (valid
    when N is a multiple of P), or (0, None, None) if it did not converge (nothing sunk).
    """
    B = step.model.B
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
    Xst[:, 0], fst[:, 0] = X0, f0
    Xs, fs = np.empty((L, B, P, n)), np.empty((L, B, P, nt))
    y0u = np.einsum("bij,bpj->bpi", step.Dyr, np.broadcast_to(useg[:, :, 0], (B, P, useg.shape[-1])))
    scale = None
    for it in range(1, min(MAX_ITER, P) + 1):
        y0 = np.einsum("bij,bpj->bpi", step.sys.Cy, Xst) + y0u
        Xend, flast, _ = march(step, V, static, Xst, fst, y0, Xs, fs)
        new = np.zeros_like(Xst)
        fnew = np.zeros_like(fst)
        new[:, 0], fnew[:, 0] = X0, f0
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
                sink(k_off + k0, Xs_t[k0 : k0 + CHUNK], fs_t[k0 : k0 + CHUNK])
            return it, Xend[:, -1], flast[:, -1]
    return 0, None, None


def run_segmented(step: Stepper, ur: np.ndarray, segments: int | None, tol: float, sink) -> tuple:
    """Run with ``segments`` (None: :func:`auto_segments`).

    Long records are cut into windows of at most ``WINDOW`` steps, each stitched by
    parareal from the previous window's end state (bounded memory).  Returns (segments
    used, largest number of fine passes of a window): (1, 1) when marched step by step."""
    B, N = step.model.B, ur.shape[1]
    P = auto_segments(B, N) if segments is None else max(1, min(int(segments), N // 2 or 1))
    X, f = np.zeros((B, step.n)), np.zeros((B, step.nt))
    passes, k0 = 0, 0
    while P > 1 and k0 < N:
        Nw = min(N - k0, max(P, WINDOW // P * P))
        it, X_end, f_end = run_parareal(step, ur[:, k0 : k0 + Nw + 1], Nw, P, tol, sink, k0, X, f)
        if not it:  # did not converge: the rest step by step from this window's start
            break
        passes, k0, X, f = max(passes, it), k0 + Nw, X_end, f_end
    if k0 >= N and passes:
        return P, passes
    run_sequential(step, ur[:, k0:], sink, k0, X, f)
    return 1, 1


__all__ = ["auto_segments", "run_parareal", "run_segmented", "run_sequential"]
