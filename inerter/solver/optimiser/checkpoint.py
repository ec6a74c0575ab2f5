"""Checkpoint of a running optimise/decide stage: an HDF5 file beside the output.

``OUT.h5.partial`` holds, as they finish,

* completed evaluations per batch name (index, ok, value vector, error), and
* optimiser states (population X and F, generation, the numpy ``Generator``
  bit-generator state as JSON) and any other plain-data trees,

so a killed run restarts with ``--resume`` without redoing finished work.  The
file's root records a fingerprint (sha256 of config and inputs); resuming with
different inputs is refused.  Nothing is pickled: values are float arrays,
states are arrays plus JSON.  The final artefact is written separately and
atomically by :func:`inerter.artefact.write_artefact`; :meth:`Checkpoint.discard`
removes the partial file afterwards.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from inerter.artefact import read_tree, write_tree
from inerter.errors import InputError
from inerter.progress import log
from inerter.solver.optimiser.runner import Outcome


def partial_path(out: str | Path) -> Path:
    """The checkpoint path for an output artefact path."""
    out = Path(out)
    return out.with_name(out.name + ".partial")


class Checkpoint:
    """A resumable store of evaluations and optimiser states.

    Parameters
    ----------
    path : path
        The ``.partial`` file.
    fingerprint : str
        Identifies the run's inputs (config text, input file hashes, seed).
    resume : bool
        Continue an existing file (it must carry the same fingerprint); without it an
        existing file is discarded and the run starts over.
    """

    def __init__(self, path: str | Path, fingerprint: str, resume: bool = False) -> None:
        self.path = Path(path)
        if self.path.exists() and resume:
            try:
                with h5py.File(self.path, "r") as h5:
                    found = h5.attrs.get("fingerprint", "")
            except OSError:
                raise InputError("checkpoint unreadable; rerun without --resume", file=self.path) from None
            if found != fingerprint:
                raise InputError(
                    "checkpoint belongs to another config or input",
                    file=self.path,
                    field="--resume",
                    expected="the same config, inputs and seed",
                )
            log(f"resuming from {self.path}")
        else:
            if self.path.exists():
                log(f"discarding old checkpoint {self.path} (pass --resume to continue it)")
                self.path.unlink()
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with h5py.File(self.path, "w") as h5:
                h5.attrs["fingerprint"] = fingerprint

    # -- evaluations -----------------------------------------------------
    def outcomes(self, batch: str) -> dict[int, Outcome]:
        """Evaluations of ``batch`` already recorded: index -> Outcome (value a float array)."""
        with h5py.File(self.path, "r") as h5:
            if f"evals/{batch}" not in h5:
                return {}
            g = h5[f"evals/{batch}"]
            out = {}
            for name in g:
                d = g[name]
                i = int(d.attrs["index"])
                ok = bool(d.attrs["ok"])
                out[i] = Outcome(
                    i, ok, np.array(d[()]) if ok else None, str(d.attrs["error"]), int(d.attrs["attempts"])
                )
            return out

    def record(self, batch: str, outcome: Outcome) -> None:
        """Store one finished evaluation (value: a float array or scalar) and flush."""
        with h5py.File(self.path, "a") as h5:
            g = h5.require_group(f"evals/{batch}")
            name = f"{outcome.index:06d}"
            if name in g:
                del g[name]
            val = np.atleast_1d(np.asarray(outcome.value, float)) if outcome.ok else np.zeros(0)
            d = g.create_dataset(name, data=val)
            d.attrs["index"] = outcome.index
            d.attrs["ok"] = bool(outcome.ok)
            d.attrs["error"] = outcome.error
            d.attrs["attempts"] = outcome.attempts

    def recorder(self, batch: str):
        """An ``on_result`` hook for :meth:`EvaluationRunner.map` that records into ``batch``."""
        return lambda o: self.record(batch, o)

    # -- plain-data states --------------------------------------------------
    def save_state(self, name: str, tree: dict) -> None:
        """Replace the state ``name`` by a nested dict of arrays/scalars/strings."""
        with h5py.File(self.path, "a") as h5:
            g = h5.require_group("states")
            if name in g:
                del g[name]
            write_tree(g.create_group(name), tree, compression=None)

    def load_state(self, name: str) -> dict | None:
        """The state ``name`` or None."""
        with h5py.File(self.path, "r") as h5:
            key = f"states/{name}"
            return read_tree(h5[key]) if key in h5 else None

    def discard(self) -> None:
        """Remove the checkpoint (after the final artefact has been written)."""
        if self.path.exists():
            self.path.unlink()


def rng_state_json(rng: np.random.Generator) -> str:
    """The bit-generator state of ``rng`` as JSON (plain ints, no pickle)."""
    return json.dumps(rng.bit_generator.state)


def rng_from_json(text: str) -> np.random.Generator:
    """A Generator restored from :func:`rng_state_json`."""
    state: dict[str, Any] = json.loads(text)
    bg = getattr(np.random, state["bit_generator"])()
    bg.state = state
    return np.random.Generator(bg)
