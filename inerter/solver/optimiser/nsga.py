"""NSGA-II (pymoo) driven one generation at a time from a plain-data state.

pymoo's own checkpoint pickles the whole algorithm.  Here the state between
generations is only what NSGA-II needs: the surviving population (X, F), the
generation count and the bit-generator state of the algorithm's random
Generator.  Each generation rebuilds a pymoo ``NSGA2`` seeded with that
population, restores the RNG state, runs one ask/tell step and returns the new
state.  An uninterrupted run and a resumed run therefore execute the very same
steps, so ``--resume`` reproduces the uninterrupted result exactly.

Settings follow Table 7-8: population 100, 100 generations, crossover fraction
80 % (SBX probability 0.8), polynomial mutation, binary tournament selection.
NSGA-II is elitist by construction (the parents compete with the offspring), so
MATLAB's "elite fraction" has no separate knob.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

ObjFun = Callable[[np.ndarray], np.ndarray]  # (n, d) -> (n, m)


@dataclass
class NsgaSettings:
    """NSGA-II settings (Table 7-8)."""

    pop_size: int = 100
    generations: int = 100
    crossover_prob: float = 0.8
    crossover_eta: float = 15.0
    mutation_eta: float = 20.0
    seed: int = 1


@dataclass
class NsgaState:
    """Population, generation and RNG state: everything needed to continue."""

    X: np.ndarray
    F: np.ndarray
    generation: int
    rng: str  # JSON of the bit-generator state

    def to_tree(self) -> dict:
        return {"X": self.X, "F": self.F, "generation": int(self.generation), "rng": self.rng}

    @classmethod
    def from_tree(cls, t: dict) -> NsgaState:
        return cls(np.asarray(t["X"], float), np.asarray(t["F"], float), int(t["generation"]), str(t["rng"]))


def _problem(fun: ObjFun, lower, upper, n_obj: int):
    from pymoo.core.problem import Problem

    class _P(Problem):
        def __init__(self):
            super().__init__(
                n_var=len(lower), n_obj=n_obj, xl=np.asarray(lower, float), xu=np.asarray(upper, float)
            )

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = np.asarray(fun(np.asarray(x, float)), float)

    return _P()


def initial_state(fun: ObjFun, lower, upper, s: NsgaSettings) -> NsgaState:
    """Generation 0: a uniform random population in the box, evaluated."""
    rng = np.random.default_rng(s.seed)
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    X = lo + rng.random((s.pop_size, lo.size)) * (hi - lo)
    F = np.asarray(fun(X), float)
    return NsgaState(X, F, 0, json.dumps(rng.bit_generator.state))


def step(state: NsgaState, fun: ObjFun, lower, upper, s: NsgaSettings) -> NsgaState:
    """One NSGA-II generation from ``state``."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.population import Population
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM

    problem = _problem(fun, lower, upper, state.F.shape[1])
    pop = Population.new(X=state.X, F=state.F)
    for ind in pop:
        ind.evaluated = {"F"}
    alg = NSGA2(
        pop_size=s.pop_size,
        sampling=pop,
        crossover=SBX(prob=s.crossover_prob, eta=s.crossover_eta),
        mutation=PM(eta=s.mutation_eta),
        eliminate_duplicates=True,
    )
    alg.setup(problem, termination=("n_gen", 10**9), seed=s.seed, verbose=False)
    alg.random_state.bit_generator.state = json.loads(state.rng)
    init = alg.ask()
    alg.tell(infills=init)  # survival of the stored population
    off = alg.ask()
    off.set("F", np.asarray(fun(off.get("X")), float))
    for ind in off:
        ind.evaluated = {"F"}
    alg.tell(infills=off)
    return NsgaState(
        np.asarray(alg.pop.get("X"), float),
        np.asarray(alg.pop.get("F"), float),
        state.generation + 1,
        json.dumps(alg.random_state.bit_generator.state),
    )


def run_nsga(
    fun: ObjFun,
    lower,
    upper,
    s: NsgaSettings,
    *,
    state: NsgaState | None = None,
    on_state: Callable[[NsgaState], None] | None = None,
    on_generation: Callable[[int], None] | None = None,
) -> NsgaState:
    """Run NSGA-II to ``s.generations``, starting from ``state`` (resume) or from scratch.

    ``on_state`` sees every new state (the checkpoint stores it).
    """
    if state is None:
        state = initial_state(fun, lower, upper, s)
        if on_state:
            on_state(state)
    while state.generation < s.generations:
        state = step(state, fun, lower, upper, s)
        if on_state:
            on_state(state)
        if on_generation:
            on_generation(state.generation)
    return state


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Boolean mask of the non-dominated rows of ``F`` (minimisation); duplicates keep the first."""
    F = np.asarray(F, float)
    n = len(F)
    keep = np.ones(n, bool)
    for i in range(n):
        if not keep[i]:
            continue
        dom = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        if dom.any():
            keep[i] = False
            continue
        same = np.all(F == F[i], axis=1)
        same[: i + 1] = False
        keep[same] = False
    return keep
