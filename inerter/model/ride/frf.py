"""Exact frequency responses of the linear ride models, batched over designs and frequencies.

The second-order form is solved directly: with the network dynamic stiffness
``K_e(jw) = jw Y_e(jw)`` (eq. 5.4, inerters and internal states included exactly)

    [-w^2 M + sum_e K_e G_e^T G_e + sum_t (k_t + jw c_t) e_u e_u^T] q = sum_t (k_t + jw c_t) e_u r

for every design and frequency at once (``numpy.linalg.solve`` on (batch, freq, n_q, n_q)),
then every output is a linear map of ``[q, q'', F_e, F_t, r]`` (:mod:`.model`).  Tyres
enter linearised about the static equilibrium (``tyre.linearised()``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from inerter.errors import AnalysisError, InputError
from inerter.model.ride.model import RideModel

#: rig input modes (thesis section 4.5.1) per model kind, as post-displacement patterns
MODES = {
    "quarter": {"heave": [1.0]},
    "half": {"heave": [1.0, 1.0], "pitch": [1.0, -1.0]},
    "full": {
        "heave": [1.0, 1.0, 1.0, 1.0],
        "pitch": [1.0, 1.0, -1.0, -1.0],
        "roll": [1.0, -1.0, 1.0, -1.0],
        "warp": [1.0, -1.0, -1.0, 1.0],
    },
}

#: batch rows x frequencies per chunk: keeps the working arrays in cache
CHUNK_ENTRIES = 16384

#: outputs computed from others (FRF only): name -> (outputs it needs, function, kinds)
DERIVED: dict = {}


def derived(name: str, needs: tuple, kinds=("quarter", "half", "full")):
    """Register a derived FRF output ``f(model, data) -> (array, labels)``."""

    def deco(fn):
        DERIVED[name] = (needs, fn, kinds)
        return fn

    return deco


@dataclass
class FrequencyResponse:
    """FRFs ``data[name]``: complex, shape (batch,) + (freq, channel, input); no batch axis
    for a single car.  Units: output unit per metre of post displacement."""

    freqs: np.ndarray
    data: dict
    labels: dict
    inputs: tuple

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]


def input_matrix(model: RideModel, inputs) -> tuple:
    """Post-displacement patterns (n_posts, m) and their labels.

    ``None``: each post alone; a mode name or list of names from :data:`MODES`; or an
    array (n_posts, m).
    """
    n = len(model.inputs)
    if inputs is None:
        return np.eye(n), tuple(model.inputs)
    modes = MODES[model.kind]
    if isinstance(inputs, str):
        inputs = [inputs]
    if isinstance(inputs, (list, tuple)) and all(isinstance(x, str) for x in inputs):
        for x in inputs:
            if x not in modes:
                raise InputError(
                    f"unknown input mode {x!r} for the {model.kind} car",
                    field="inputs",
                    expected="one of " + ", ".join(modes),
                )
        return np.array([modes[x] for x in inputs]).T, tuple(inputs)
    U = np.asarray(inputs, dtype=float)
    if U.ndim == 1:
        U = U[:, None]
    if U.shape[0] != n or not np.all(np.isfinite(U)):
        raise InputError(
            f"input pattern of shape {U.shape}",
            field="inputs",
            expected=f"finite array with {n} rows (posts {', '.join(model.inputs)})",
        )
    return U, tuple(f"input{i}" for i in range(U.shape[1]))


def element_stiffness(model: RideModel, omega: np.ndarray) -> list:
    """Dynamic stiffness K_e(jw) [N/m] of every element, each (batch, freq)."""
    out = []
    for el in model.elements:
        K = el.spec.network.dynamic_stiffness(omega, el.spec.values)
        out.append(np.broadcast_to(K, (model.B, omega.size)))
    return out


def frequency_response(model: RideModel, freqs, outputs=None, inputs=None) -> FrequencyResponse:
    """FRFs of ``outputs`` (default: all available) for ``inputs`` at ``freqs`` [Hz].

    Parameters
    ----------
    model : RideModel
        From :func:`~inerter.model.ride.builders.full_car` etc.
    freqs : array_like, shape (F,)
        Frequencies [Hz], > 0.
    outputs : sequence of str, optional
        Names from :data:`~inerter.model.ride.model.OUTPUTS` plus the ratios of
        :data:`DERIVED`: ``apparent_mass`` (eq. 5.1, axle suspension force / axle body
        acceleration [kg]; half and full car), ``susp_dynamic_stiffness`` (eq. 4.13,
        suspension force / wheel travel [N/m]) and ``tyre_dynamic_stiffness`` (eq. 4.16,
        CPL / tyre deflection [N/m]) per station.
    inputs : see :func:`input_matrix`.

    Returns
    -------
    FrequencyResponse
    """
    f = np.asarray(freqs, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError("frequencies must be finite and > 0", field="freqs", expected="positive Hz")
    extra = [k for k, (_, _, kinds) in DERIVED.items() if model.kind in kinds]
    names = list(outputs) if outputs is not None else model.available_outputs() + extra
    base = [n for n in names if n not in DERIVED]
    for n in names:
        if n in DERIVED:
            needs, _, kinds = DERIVED[n]
            if model.kind not in kinds:
                raise InputError(
                    f"output {n!r} is not defined for the {model.kind} car",
                    field="outputs",
                    expected="one of " + ", ".join(model.available_outputs() + extra),
                )
            base += [k for k in needs if k not in base]
    U, in_labels = input_matrix(model, inputs)
    S, blocks = model.output_matrix(base)
    step = max(1, CHUNK_ENTRIES // f.size)
    out = np.empty((model.B, f.size, S.shape[1], U.shape[1]), complex)
    for i in range(0, model.B, step):  # chunks of the batch: working arrays stay in cache
        out[i : i + step] = _frf_core(model.take(slice(i, i + step)), f, U, S[i : i + step])
    data = {k: out[:, :, sl] for k, (sl, _) in blocks.items()}
    labels = {k: lab for k, (_, lab) in blocks.items()}
    for n in names:
        if n in DERIVED:
            with np.errstate(divide="ignore", invalid="ignore"):
                data[n], labels[n] = DERIVED[n][1](model, data)
    data = {k: data[k] for k in names}
    labels = {k: labels[k] for k in names}
    if model.batch is None:
        data = {k: v[0] for k, v in data.items()}
    return FrequencyResponse(f, data, labels, in_labels)


def _frf_core(model: RideModel, f: np.ndarray, U: np.ndarray, S: np.ndarray) -> np.ndarray:
    """FRFs (B, F, channels, m) of output matrix ``S`` for one chunk of the batch."""
    used = np.any(S != 0, axis=(0, 1))  # signals the outputs need
    w = 2 * np.pi * f
    B, nq, F, m = model.B, model.n_q, f.size, U.shape[1]
    # structure-of-arrays layout: (row, col, batch, freq) so each entry is one long vector
    Z = np.zeros((nq, nq, B, F), complex)
    for i in range(nq):
        for j in range(nq):
            if np.any(model.M[:, i, j]):
                Z[i, j] = -(w**2)[None, :] * model.M[:, i, j, None]
    Ke = element_stiffness(model, w)
    for el, K in zip(model.elements, Ke, strict=True):
        nz = [i for i in range(nq) if np.any(el.G[:, i])]
        for i in nz:
            for j in nz:
                Z[i, j] += (el.G[:, i] * el.G[:, j])[:, None] * K
    R = np.zeros((nq, m, B, F), complex)
    kts = []
    for t in model.tyres:
        k, c = t.tyre.linearised()
        kt = t.weight * (k + 1j * w * c)
        kts.append(kt)
        Z[t.u, t.u] += kt
        R[t.u] += U[t.road][:, None, None] * kt
    qT = np.moveaxis(solve_small(Z, R), 1, 3)  # (nq, B, F, m)
    sig = np.empty((model.n_sig, B, F, m), complex)
    sig[:nq] = qT
    sig[nq : 2 * nq] = -(w**2)[None, None, :, None] * qT
    for i, (el, K) in enumerate(zip(model.elements, Ke, strict=True)):
        row = model.sig("F", i)
        sig[row] = K[..., None] * np.einsum("bj,jbfm->bfm", el.G, qT) if used[row] else 0.0
    for i, (t, kt) in enumerate(zip(model.tyres, kts, strict=True)):
        row = model.sig("Ft", i)
        sig[row] = kt[None, :, None] * (U[t.road][None, None, :] - qT[t.u]) if used[row] else 0.0
    sig[model.sig("r") :] = U[:, None, None, :]
    sig = np.ascontiguousarray(np.moveaxis(sig, 0, 1)).reshape(B, model.n_sig, F * m)
    out = (S @ sig.view(np.float64)).view(complex)  # real S on (re, im) pairs: a real GEMM
    return np.moveaxis(out.reshape(B, -1, F, m), 1, 2)  # (B, F, channels, m)


PIVOT_RTOL = 1e-6  # smaller relative pivots are re-solved with LAPACK (partial pivoting)


def solve_small(Z: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Solve Z x = R for stacks of small systems in "structure of arrays" layout.

    Z (n, n, N...), R (n, m, N...) -> x (n, m, N...).  Gaussian elimination vectorised over
    the N systems (one array operation per entry instead of one LAPACK call per system,
    which dominates for N ~ 1e5..1e6 systems of size 4..8).  Systems meeting a pivot
    smaller than ``PIVOT_RTOL`` times the largest entry of its row are solved again by
    ``numpy.linalg.solve`` (partial pivoting), so the result is as robust as LAPACK's.
    """
    n, m = Z.shape[0], R.shape[1]
    A = np.concatenate([Z, R], axis=1)  # (n, n + m, ...), a copy
    bad = np.zeros(Z.shape[2:], dtype=bool)
    for k in range(n):
        piv = A[k, k].copy()
        scale = np.max(np.abs(A[k, k:n]), axis=0)
        small = np.abs(piv) <= PIVOT_RTOL * scale
        if np.any(small):
            bad |= small
            piv[small] = 1.0
        A[k, k:] /= piv
        for i in range(k + 1, n):
            A[i, k:] -= A[i, k] * A[k, k:]
    x = np.empty((n, m) + Z.shape[2:], A.dtype)
    for k in range(n - 1, -1, -1):  # back substitution (unit diagonal)
        x[k] = A[k, n:]
        for j in range(k + 1, n):
            x[k] -= A[k, j] * x[j]
    if np.any(bad):
        Zb = np.moveaxis(Z[:, :, bad], 2, 0)
        Rb = np.moveaxis(R[:, :, bad], 2, 0)
        try:
            x[:, :, bad] = np.moveaxis(np.linalg.solve(Zb, Rb), 0, 2)
        except np.linalg.LinAlgError:
            raise AnalysisError("singular ride-model matrix at some frequency", field="frf") from None
    return x


@derived("apparent_mass", ("susp_force", "body_acc"), kinds=("half", "full"))
def _apparent_mass(model: RideModel, data: dict):
    """Eq. (5.1) per axle: sum of the axle's suspension forces over its mean body acceleration."""
    axles, cols = [], []
    for axle in ("front", "rear"):
        idx = [i for i, st in enumerate(model.stations) if st.axle == axle]
        force = data["susp_force"][:, :, idx].sum(axis=2)
        acc = data["body_acc"][:, :, idx].mean(axis=2)
        cols.append(force / acc)  # eq. (5.1)
        axles.append(axle)
    return np.stack(cols, axis=2), tuple(axles)


@derived("susp_dynamic_stiffness", ("susp_force", "wheel_travel"))
def _susp_kdyn(model: RideModel, data: dict):
    """Eq. (4.13): K_dyn = F_susp / x_susp per station, x_susp the wheel travel [N/m]."""
    return data["susp_force"] / data["wheel_travel"], tuple(st.name for st in model.stations)


@derived("tyre_dynamic_stiffness", ("cpl", "tyre_deflection"))
def _tyre_kdyn(model: RideModel, data: dict):
    """Eq. (4.16): K_tyre_dyn = CPL / x_tyre per station [N/m]."""
    return data["cpl"] / data["tyre_deflection"], tuple(st.name for st in model.stations)


__all__ = ["DERIVED", "MODES", "FrequencyResponse", "element_stiffness", "frequency_response", "input_matrix"]
