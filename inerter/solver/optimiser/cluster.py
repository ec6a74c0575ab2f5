"""Pick N representative setups spread over a Pareto set (section 7.5.3, fig. 7-17, 7-18).

Objectives are min-max normalised over the set first, so each counts alike.
Methods, chosen by name from :data:`CLUSTERINGS`:

``kmeans``
    seeded k-means++ initialisation and Lloyd iterations; each cluster is
    represented by its member closest to the centroid (a real Pareto setup);
``maxmin``
    deterministic farthest-point spread: start at the point nearest the ideal
    point, then repeatedly add the point farthest from those chosen.

Both return indices into the set, sorted by the first objective.
"""

from __future__ import annotations

import numpy as np

from inerter.errors import InputError

CLUSTERINGS: dict[str, callable] = {}


def register(name: str):
    def deco(fn):
        CLUSTERINGS[name] = fn
        return fn

    return deco


def normalise(F) -> np.ndarray:
    """Min-max normalisation per column (a constant column becomes 0)."""
    F = np.asarray(F, float)
    lo, span = F.min(0), np.ptp(F, axis=0)
    return (F - lo) / np.where(span > 0, span, 1.0)


@register("kmeans")
def kmeans_representatives(F, n: int, seed: int = 0, iterations: int = 100) -> np.ndarray:
    """Indices of ``n`` k-means representatives of the rows of ``F``."""
    Z = normalise(F)
    rng = np.random.default_rng(seed)
    centres = [Z[rng.integers(len(Z))]]
    for _ in range(1, n):  # k-means++ seeding
        d2 = np.min([((Z - c) ** 2).sum(1) for c in centres], axis=0)
        p = d2 / d2.sum() if d2.sum() > 0 else np.full(len(Z), 1.0 / len(Z))
        centres.append(Z[rng.choice(len(Z), p=p)])
    C = np.array(centres)
    for _ in range(iterations):
        lab = np.argmin(((Z[:, None, :] - C[None]) ** 2).sum(-1), axis=1)
        newC = np.array([Z[lab == k].mean(0) if np.any(lab == k) else C[k] for k in range(n)])
        if np.allclose(newC, C):
            break
        C = newC
    lab = np.argmin(((Z[:, None, :] - C[None]) ** 2).sum(-1), axis=1)
    reps = []
    for k in range(n):
        members = np.flatnonzero(lab == k)
        if members.size:
            reps.append(int(members[np.argmin(((Z[members] - C[k]) ** 2).sum(1))]))
    return np.array(sorted(set(reps)), int)


@register("maxmin")
def maxmin_representatives(F, n: int, seed: int = 0) -> np.ndarray:
    """Indices of ``n`` farthest-point representatives (deterministic; ``seed`` unused)."""
    Z = normalise(F)
    chosen = [int(np.argmin((Z**2).sum(1)))]
    d = ((Z - Z[chosen[0]]) ** 2).sum(1)
    while len(chosen) < n:
        i = int(np.argmax(d))
        if d[i] <= 0:
            break
        chosen.append(i)
        d = np.minimum(d, ((Z - Z[i]) ** 2).sum(1))
    return np.array(sorted(chosen), int)


def representatives(F, n: int, method: str = "kmeans", seed: int = 0) -> np.ndarray:
    """``n`` representative row indices of ``F`` (all rows if there are at most ``n``), by J1."""
    if method not in CLUSTERINGS:
        raise InputError(
            f"unknown clustering {method!r}", field="cluster", expected="one of " + ", ".join(CLUSTERINGS)
        )
    F = np.asarray(F, float)
    idx = np.arange(len(F)) if len(F) <= n else CLUSTERINGS[method](F, n, seed=seed)
    return idx[np.argsort(F[idx, 0], kind="stable")]
