"""The decide stage's chain of laps: the packing round trip, the path, the plan, and a chain run
with a fake lap whose time depends on where it started."""

import numpy as np
import pytest

from inerter.objectives.decide import pack_trace
from inerter.objectives.decide_chain import (
    chain_lanes,
    chain_laps,
    chain_order,
    lane_noise,
    pack_lap,
    pack_warm,
    ranking_margin,
    run_chains,
    unpack_lap,
    unpack_warm,
)
from inerter.solver.optimiser.checkpoint import Checkpoint
from inerter.solver.optimiser.runner import EvaluationRunner


def test_warm_and_lap_round_trip_exactly():
    warm = {"u": np.array([0.1, -0.2, 1e-300]), "x0": np.arange(5.0), "factor": 0.93, "e": np.zeros(0)}
    back = unpack_warm(pack_warm(warm))
    assert set(back) == set(warm) and back["factor"] == 0.93 and isinstance(back["factor"], float)
    for k in ("u", "x0", "e"):
        np.testing.assert_array_equal(back[k], warm[k])
    trace = pack_trace(12.5, [0.0, 1.0], [3.0, 4.0], converged=False)
    t2, w2 = unpack_lap(pack_lap(trace, warm))
    np.testing.assert_array_equal(t2, trace)
    np.testing.assert_array_equal(w2["u"], warm["u"])
    assert unpack_lap(pack_lap(trace, None))[1] is None


def test_chain_order_walks_a_line_from_one_end():
    x = np.array([0.3, 0.9, 0.0, 0.6, 1.0, 0.1])
    X = np.column_stack([x, 7.0 * np.ones_like(x), 100 * x ** 2])   # a shared variable is ignored
    order = chain_order(X)
    assert sorted(order) == list(range(6))
    assert list(x[order]) in (sorted(x), sorted(x)[::-1])
    assert chain_order(X) == order and chain_order(np.zeros((0, 2))) == []


def test_chain_lanes_go_forward_and_back_from_either_end():
    assert chain_lanes([2, 0, 1]) == [[(2, None), (0, 2), (1, 0)], [(1, None), (0, 1), (2, 0)]]
    assert chain_lanes([4]) == [[(4, None)]] and chain_lanes([]) == []
    assert [chain_laps(n) for n in (0, 1, 2, 5)] == [0, 1, 4, 10]


@pytest.mark.parametrize("n", [2, 3, 6, 7])
def test_a_rounds_laps_start_from_earlier_rounds_only(n):
    """Step j of both lanes is one round: its sources were solved in rounds before it (so the
    round's laps can run side by side), and every candidate is solved once in each lane."""
    lanes = chain_lanes(list(range(n)))
    solved_in: dict = {}
    for j in range(n):
        for lane in lanes:
            k, src = lane[j]
            assert src is None or min(solved_in[src]) < j
        for lane in lanes:
            solved_in.setdefault(lane[j][0], []).append(j)
    assert all(len(v) == 2 for v in solved_in.values()) and sorted(solved_in) == list(range(n))


def _fake_task(payload):
    """Lap time = the set-up's own time + a start penalty: 5 ms afresh, else 1 ms per unit of
    distance to the set-up the start came from (so the best start is the nearest solved one)."""
    if payload["x"] == 99.0:
        raise RuntimeError("no lap")
    warm = payload.get("warm")
    pen = 0.005 if warm is None else 0.001 * abs(warm["x"] - payload["x"])
    t = 10.0 + 0.01 * payload["x"] + pen
    return pack_lap(pack_trace(t, [0.0, 1.0], [1.0, 1.0]), {"x": payload["x"], "u": np.ones(2)})


def test_run_chains_keeps_each_candidates_faster_lap_and_resumes(tmp_path):
    xs = {"a": [3.0, 0.0, 1.0, 2.0], "b": [0.0, 99.0, 1.0]}
    payloads = {n: [{"x": x} for x in v] for n, v in xs.items()}
    designs = {n: np.array(v)[:, None] for n, v in xs.items()}
    ck = Checkpoint(tmp_path / "c.partial", "fp")
    with EvaluationRunner.from_options(None, None, 0) as runner:
        rounds = []
        out = run_chains(runner, ck, payloads, designs, _fake_task, on_step=rounds.append)
    assert rounds == [4, 4, 4, 2]     # a: two lanes of 4 laps, b: two of 3, side by side
    a = out["a"]
    # a's path 3, 2, 1, 0: forward from 3 afresh (+5 ms), backward from 0 afresh, every warm
    # lap from a neighbour 1 apart
    for k, x in enumerate(xs["a"]):
        t = float(a[k]["outcome"].value[0])
        assert a[k]["outcome"].ok and t == pytest.approx(10.0 + 0.01 * x + 0.001)
    assert a[0]["passes"] == pytest.approx([10.035, 10.031])      # forward afresh, backward from 2
    assert a[1]["passes"] == pytest.approx([10.001, 10.005])      # the far end: forward from 1, afresh
    b = out["b"]
    # b's path 99, 1, 0 starts at 99 (the farthest from the centroid of 0, 99, 1), whose lap fails
    # in both lanes; forward, 1 then starts afresh and 0 from 1; backward: 0 afresh, 1 from 0
    assert not b[1]["outcome"].ok and "no lap" in b[1]["outcome"].error and b[1]["passes"] == [None, None]
    assert b[2]["passes"] == pytest.approx([10.015, 10.011])
    assert b[0]["passes"] == pytest.approx([10.001, 10.005])
    # resumed from the checkpoint, nothing runs again and the numbers are the same
    ck2 = Checkpoint(tmp_path / "c.partial", "fp", resume=True)

    def boom(payload):
        raise AssertionError("re-ran a recorded lap")

    with EvaluationRunner.from_options(None, None, 0) as runner:
        again = run_chains(runner, ck2, payloads, designs, boom)
    for n in xs:
        for r1, r2 in zip(out[n], again[n], strict=True):
            assert r1["passes"] == r2["passes"]
            if r1["outcome"].ok:
                np.testing.assert_array_equal(r1["outcome"].value, r2["outcome"].value)


def test_run_chains_gives_the_same_laps_on_two_worker_processes(tmp_path):
    """The lanes of a round run side by side on a pool; every round waits for its laps, so the
    numbers are the serial runner's (the order laps finish in does not matter)."""
    xs = [0.0, 0.5, 2.0, 1.0, 3.5]
    payloads = {"a": [{"x": x} for x in xs]}
    designs = {"a": np.array(xs)[:, None]}
    got = {}
    for name, runner in (("serial", EvaluationRunner("serial")),
                         ("processes", EvaluationRunner("processes", workers=2))):
        with runner:
            got[name] = run_chains(runner, Checkpoint(tmp_path / f"{name}.partial", "fp"), payloads,
                                   designs, _fake_task)["a"]
    for r1, r2 in zip(got["serial"], got["processes"], strict=True):
        assert r1["passes"] == r2["passes"] and len(r1["passes"]) == 2
        np.testing.assert_array_equal(r1["outcome"].value, r2["outcome"].value)


def test_lane_noise_is_the_largest_gap_between_a_candidates_two_lanes():
    passes = [[130.40, 130.46], [130.50, 130.49], [130.44, None], [130.30]]
    z = lane_noise(passes)
    # only the first two have two finite laps: gaps 60 ms and 10 ms
    assert z["lanes_compared"] == 2
    assert z["path_noise_s"] == pytest.approx(0.06, abs=1e-12)
    assert z["path_noise_median_s"] == pytest.approx(0.035, abs=1e-12)
    assert lane_noise([[130.3]])["path_noise_s"] is None          # one candidate: one lane
    assert lane_noise([])["lanes_compared"] == 0                 # not a chain
    assert lane_noise([[float("nan"), 130.0]])["path_noise_s"] is None


def test_ranking_margin_compares_the_lead_with_the_noise():
    laps = [130.45, 130.40, float("nan"), 130.43]
    r = ranking_margin(laps, 0.02)
    assert r["chosen_margin_s"] == pytest.approx(0.03, abs=1e-12) and r["ranking_resolved"] is True
    assert ranking_margin(laps, 0.05)["ranking_resolved"] is False
    assert ranking_margin(laps, None)["ranking_resolved"] is None
    assert ranking_margin([130.4, float("nan")], 0.01) == {"chosen_margin_s": None, "ranking_resolved": None}
