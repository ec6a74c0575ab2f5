"""One evaluation runner for DoE runs and lap simulations.

A *task* is ``func(payload)`` for one payload; the runner maps a function over
many payloads on a backend chosen by name from :data:`BACKENDS`:

``serial``
    in this process, in order;
``processes``
    a local process pool (``concurrent.futures``, spawn start method);
``dask``
    Dask distributed: a running scheduler (``tcp://host:8786``) or a
    ``LocalCluster`` of ``workers`` processes (``processes=False`` gives a
    threaded cluster, used by the tests).

Every task runs inside :func:`_attempt`, which pins BLAS threads to one,
retries a raising task ``retries`` times and then returns a failed
:class:`Outcome` instead of raising, so one bad evaluation never loses the rest
of the batch.  Results come back in payload order whatever the backend, and an
``on_result`` callback sees each outcome as soon as it finishes (the checkpoint
uses it).  Payloads and results cross process boundaries through the
backends' own transport; nothing is stored with pickle.
"""

from __future__ import annotations

import os
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from inerter.errors import InputError

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pin_threads() -> None:
    """Pin BLAS/OpenMP thread pools to one thread (workers share 2 cores; oversubscription
    made Kriging fits 5x slower)."""
    for var in _THREAD_VARS:
        os.environ[var] = "1"
    try:  # pools already started in this process
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)
    except Exception:  # noqa: BLE001 - optional
        pass


@dataclass
class Outcome:
    """The result of one task.

    Attributes
    ----------
    index : int
        Position of the payload in the batch.
    ok : bool
        True when the task returned.
    value : Any
        The returned value (``None`` when failed).
    error : str
        The last error message ("" when ok).
    attempts : int
        Number of attempts made.
    """

    index: int
    ok: bool
    value: Any = None
    error: str = ""
    attempts: int = 1


def _attempt(func: Callable[[Any], Any], payload: Any, index: int, retries: int) -> Outcome:
    """Run ``func(payload)`` with up to ``retries`` retries; never raises an Exception."""
    pin_threads()
    err = ""
    for k in range(retries + 1):
        try:
            return Outcome(index, True, func(payload), "", k + 1)
        except Exception as exc:  # noqa: BLE001 - recorded, not lost
            last = traceback.extract_tb(exc.__traceback__)[-1:] or [None]
            where = f" at {last[0].filename}:{last[0].lineno}" if last[0] is not None else ""
            err = f"{type(exc).__name__}: {exc}{where}"
    return Outcome(index, False, None, err, retries + 1)


OnResult = Callable[[Outcome], None]
BACKENDS: dict[str, type[Backend]] = {}


def register(name: str):
    """Class decorator adding a backend to :data:`BACKENDS`."""

    def deco(cls):
        BACKENDS[name] = cls
        cls.name = name
        return cls

    return deco


class Backend:
    """Interface: ``map(func, payloads, indices, retries, on_result) -> list[Outcome]``."""

    name = "base"

    def __init__(self, workers: int = 1, scheduler: str | None = None, processes: bool = True) -> None:
        self.workers = max(1, int(workers))
        self.scheduler = scheduler
        self.processes = processes

    def map(self, func, payloads, indices, retries, on_result):  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:
        """Release pools/clients."""


@register("serial")
class SerialBackend(Backend):
    def map(self, func, payloads, indices, retries, on_result):
        out = []
        for i, p in zip(indices, payloads, strict=False):
            o = _attempt(func, p, i, retries)
            on_result(o)
            out.append(o)
        return out


@register("processes")
class ProcessBackend(Backend):
    def __init__(self, *a, **kw) -> None:
        super().__init__(*a, **kw)
        self._pool = None

    def _get(self):
        if self._pool is None:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            pin_threads()  # inherited by the children's environment
            self._pool = ProcessPoolExecutor(
                self.workers, mp_context=mp.get_context("spawn"), initializer=pin_threads
            )
        return self._pool

    def map(self, func, payloads, indices, retries, on_result):
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        pool = self._get()
        futs = {pool.submit(_attempt, func, p, i, retries): i
                for i, p in zip(indices, payloads, strict=False)}
        out = []
        for fut in as_completed(futs):
            try:
                o = fut.result()
            except BrokenProcessPool as exc:  # a worker died: record, keep the others
                o = Outcome(futs[fut], False, None, f"worker died: {exc}", 1)
            on_result(o)
            out.append(o)
        return out

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


@register("dask")
class DaskBackend(Backend):
    connect_timeout = "10s"  # for --scheduler

    def __init__(self, *a, **kw) -> None:
        super().__init__(*a, **kw)
        self._client = None
        self._cluster = None

    def _get(self):
        if self._client is None:
            from distributed import Client, LocalCluster

            pin_threads()
            if self.scheduler:
                try:
                    self._client = Client(self.scheduler, timeout=self.connect_timeout)
                except (OSError, TimeoutError) as exc:
                    raise InputError(
                        f"cannot connect: {exc}",
                        field="--scheduler",
                        expected="a running Dask scheduler tcp://host:port",
                    ) from None
            else:
                kw = dict(
                    n_workers=self.workers,
                    threads_per_worker=1,
                    processes=self.processes,
                    dashboard_address=":0",   # its HTTP server on a free port, never 8787
                )
                if self.processes:
                    kw["env"] = {v: "1" for v in _THREAD_VARS}
                self._cluster = LocalCluster(**kw)
                self._client = Client(self._cluster)
        return self._client

    def map(self, func, payloads, indices, retries, on_result):
        from distributed import as_completed

        client = self._get()
        futs = [
            client.submit(_attempt, func, p, i, retries, pure=False, retries=retries)
            for i, p in zip(indices, payloads, strict=False)
        ]
        where = {f.key: i for f, i in zip(futs, indices, strict=False)}
        out = []
        for fut in as_completed(futs):
            try:
                o = fut.result()
            except Exception as exc:  # noqa: BLE001 - worker lost after the scheduler's retries
                o = Outcome(where[fut.key], False, None, f"{type(exc).__name__}: {exc}", retries + 1)
            on_result(o)
            out.append(o)
        return out

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None


class EvaluationRunner:
    """Map a function over payloads on a chosen backend, with retries and a per-result hook.

    Parameters
    ----------
    backend : str
        A name from :data:`BACKENDS`.
    workers : int
        Worker count for ``processes`` and a Dask ``LocalCluster``.
    scheduler : str, optional
        Address of a running Dask scheduler (implies ``dask``).
    retries : int
        Retries of a raising task before it is recorded as failed.
    processes : bool
        For a Dask ``LocalCluster``: worker processes (True) or threads (False).
    """

    def __init__(
        self,
        backend: str = "serial",
        workers: int = 1,
        scheduler: str | None = None,
        retries: int = 1,
        processes: bool = True,
    ) -> None:
        if scheduler:
            backend = "dask"
        if backend not in BACKENDS:
            raise InputError(
                f"unknown backend {backend!r}", field="backend", expected="one of " + ", ".join(BACKENDS)
            )
        self.retries = int(retries)
        self.backend = BACKENDS[backend](workers=workers, scheduler=scheduler, processes=processes)

    @classmethod
    def from_options(cls, workers: int | None, scheduler: str | None, retries: int = 1) -> EvaluationRunner:
        """The CLI's choice: ``--scheduler`` -> dask; ``--workers N>1`` -> Dask LocalCluster; else serial."""
        if scheduler:
            return cls("dask", scheduler=scheduler, retries=retries)
        if workers and workers > 1:
            return cls("dask", workers=workers, retries=retries)
        return cls("serial", retries=retries)

    def map(
        self,
        func: Callable[[Any], Any],
        payloads: Sequence[Any],
        *,
        skip: dict[int, Outcome] | None = None,
        on_result: OnResult | None = None,
    ) -> list[Outcome]:
        """Evaluate ``func`` on every payload not in ``skip``.

        Parameters
        ----------
        func : callable
            A module-level function (it is shipped to workers).
        payloads : sequence
            One entry per task.
        skip : dict, optional
            index -> Outcome already known (e.g. from a checkpoint); not re-run.
        on_result : callable, optional
            Called with each new :class:`Outcome` as it finishes.

        Returns
        -------
        list of Outcome
            In payload order.
        """
        skip = dict(skip or {})
        todo = [i for i in range(len(payloads)) if i not in skip]
        hook = on_result or (lambda o: None)
        new = self.backend.map(func, [payloads[i] for i in todo], todo, self.retries, hook) if todo else []
        res = {**skip, **{o.index: o for o in new}}
        return [res[i] for i in range(len(payloads))]

    def close(self) -> None:
        self.backend.close()

    def __enter__(self) -> EvaluationRunner:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
