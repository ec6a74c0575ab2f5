"""The evaluation runner: same results on every backend, failures retried then recorded."""

import pytest

from inerter.errors import InputError
from inerter.solver.optimiser.runner import BACKENDS, EvaluationRunner, Outcome

_CALLS: dict = {}


def square_or_fail(x):
    """x**2; a negative payload always fails; 'flaky' fails once then works (threads share _CALLS)."""
    if isinstance(x, str):
        _CALLS[x] = _CALLS.get(x, 0) + 1
        if _CALLS[x] == 1:
            raise RuntimeError("transient")
        return -1.0
    if x < 0:
        raise ValueError(f"negative {x}")
    return float(x) ** 2


def test_serial_results_in_order_and_failures_kept():
    seen = []
    with EvaluationRunner("serial", retries=2) as r:
        outs = r.map(square_or_fail, [1, 2, -3, 4], on_result=seen.append)
    assert [o.index for o in outs] == [0, 1, 2, 3]
    assert [o.value for o in outs if o.ok] == [1.0, 4.0, 16.0]
    bad = outs[2]
    assert not bad.ok and bad.attempts == 3 and "negative -3" in bad.error
    assert len(seen) == 4


def test_transient_failure_is_retried():
    _CALLS.clear()
    with EvaluationRunner("serial", retries=1) as r:
        (o,) = r.map(square_or_fail, ["flaky"])
    assert o.ok and o.attempts == 2


def test_skip_does_not_rerun():
    known = {1: Outcome(1, True, 99.0)}
    with EvaluationRunner("serial") as r:
        outs = r.map(square_or_fail, [1, 2, 3], skip=known)
    assert [o.value for o in outs] == [1.0, 99.0, 9.0]


@pytest.mark.parametrize(
    "backend,kw", [("processes", {"workers": 2}), ("dask", {"workers": 2, "processes": False})]
)
def test_backends_agree_with_serial(backend, kw):
    payloads = [0.5 * k for k in range(12)] + [-1.0]
    with EvaluationRunner("serial") as r:
        ref = r.map(square_or_fail, payloads)
    with EvaluationRunner(backend, retries=1, **kw) as r:
        got = r.map(square_or_fail, payloads)
    assert [(o.index, o.ok, o.value) for o in got] == [(o.index, o.ok, o.value) for o in ref]
    assert not got[-1].ok and got[-1].attempts == 2


def test_unknown_backend_lists_valid_names():
    with pytest.raises(InputError, match="serial"):
        EvaluationRunner("mpi")
    assert {"serial", "processes", "dask"} <= set(BACKENDS)


def test_from_options():
    assert EvaluationRunner.from_options(None, None).backend.name == "serial"
    assert EvaluationRunner.from_options(2, None).backend.name == "dask"


def test_dask_scheduler_address():
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as cl:
        with EvaluationRunner(scheduler=cl.scheduler_address) as r:
            assert r.backend.name == "dask"
            outs = r.map(square_or_fail, [3.0, -1.0])
    assert outs[0].ok and outs[0].value == 9.0 and not outs[1].ok


def test_unreachable_scheduler_is_input_error(monkeypatch):
    from inerter.solver.optimiser.runner import DaskBackend

    monkeypatch.setattr(DaskBackend, "connect_timeout", "1s")
    with pytest.raises(InputError, match="scheduler"), EvaluationRunner(scheduler="tcp://127.0.0.1:1") as r:
        r.map(square_or_fail, [1.0])
