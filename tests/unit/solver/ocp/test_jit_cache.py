"""The disk cache of compiled RK4 steps: reused, keyed by the code, the same numbers as casadi's jit."""

import casadi as ca
import numpy as np
import pytest

from inerter.solver.ocp import jit_cache

pytestmark = pytest.mark.skipif(jit_cache.compiler() is None, reason="no C compiler")


def _step(c: float = 0.3):
    """A nonlinear toy step (state, numeric input, decision, step) with the car step's options."""
    x, pn, pd, h = ca.SX.sym("x", 2), ca.SX.sym("pn"), ca.SX.sym("pd"), ca.SX.sym("h")
    xn = ca.vertcat(x[0] + h * ca.sin(x[1] + pd) * ca.exp(-x[0]),
                    x[1] + h * (pn - c * x[0] ** 2 + pd * ca.atan(x[1])))
    return ca.Function("toy_step", [x, pn, pd, h], [xn], ["x", "pn", "pd", "h"], ["x_next"],
                       {"is_diff_in": [True, False, True, False]})


@pytest.fixture
def folder(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv(jit_cache.ENV, str(d))
    return d


ARGS = ([0.4, -0.7], 1.3, 0.2, 0.05)


def test_a_step_is_compiled_once_and_then_loaded(folder):
    first = jit_cache.cached_function(_step(), ["-O2"])
    files = sorted(folder.glob("*.so"))
    assert len(files) == 1 and files[0].name.startswith("toy_step_")
    stamp = files[0].stat().st_mtime_ns
    again = jit_cache.cached_function(_step(), ["-O2"])          # the same code: no new entry
    assert sorted(folder.glob("*.so")) == files
    assert files[0].stat().st_mtime_ns >= stamp                  # touched (least recently used goes first)
    assert [p.name for p in folder.iterdir()] == [files[0].name]   # no build leftovers
    np.testing.assert_array_equal(np.asarray(first(*ARGS)), np.asarray(again(*ARGS)))
    assert first.name() == "toy_step" and first.name_in() == ["x", "pn", "pd", "h"]


def test_the_cached_step_and_its_reverse_are_casadis_jit_numbers(folder, tmp_path):
    """The same C code through the same compiler commands as casadi's shell jit: bit for bit."""
    cached = jit_cache.cached_function(_step(), ["-O2"])
    plain = _step()
    jit = ca.Function("toy_step", plain.sx_in(), plain.call(plain.sx_in()), plain.name_in(),
                      plain.name_out(), {"jit": True, "compiler": "shell", "jit_cleanup": True,
                                         "is_diff_in": [True, False, True, False],
                                         "jit_options": {"flags": ["-O2"], "directory": f"{tmp_path}/"}})
    y = np.asarray(cached(*ARGS))
    np.testing.assert_array_equal(y, np.asarray(jit(*ARGS)))
    np.testing.assert_allclose(y, np.asarray(plain(*ARGS)), rtol=1e-15)
    seed = [0.3, -1.1]
    adj = [np.asarray(v) for v in cached.reverse(1)(*ARGS, y, seed)]
    ref = [np.asarray(v) for v in jit.reverse(1)(*ARGS, y, seed)]
    for i in (0, 2):                    # the state's and the decision's adjoints
        np.testing.assert_array_equal(adj[i], ref[i])
        assert np.any(adj[i] != 0)
    # and through a map's gradient, as the lap uses it
    u = ca.MX.sym("u", 1, 20)
    grads = []
    for F in (cached, jit):
        X = F.mapaccum(20)(ca.DM(ARGS[0]), ca.DM.ones(1, 20), u, ca.DM.ones(1, 20) * 0.05)
        g = ca.Function("g", [u], [ca.gradient(ca.sumsqr(X[:, -1]), u)])
        grads.append(np.asarray(g(np.linspace(-0.2, 0.2, 20))))
    np.testing.assert_array_equal(grads[0], grads[1])
    assert np.all(np.isfinite(grads[0])) and np.any(grads[0] != 0)


def test_other_code_or_flags_are_new_entries_and_old_ones_are_pruned(folder, monkeypatch):
    monkeypatch.setattr(jit_cache, "MAX_ENTRIES", 2)
    a = jit_cache.cached_function(_step(0.3), ["-O2"])
    b = jit_cache.cached_function(_step(0.4), ["-O2"])           # another constant in the code
    assert len(list(folder.glob("*.so"))) == 2
    assert float(a(*ARGS)[1]) != float(b(*ARGS)[1])
    jit_cache.cached_function(_step(0.3), ["-O1"])               # other flags: a third entry
    names = list(folder.glob("*.so"))
    assert len(names) == 2                                         # the least recently used went


def test_off_or_unwritable_means_casadis_own_jit(tmp_path, monkeypatch):
    monkeypatch.setenv(jit_cache.ENV, "off")
    assert jit_cache.cache_dir() is None and jit_cache.cached_function(_step(), ["-O2"]) is None
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(jit_cache.ENV, str(blocker / "jit"))
    assert jit_cache.cached_function(_step(), ["-O2"]) is None
    monkeypatch.delenv(jit_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert jit_cache.cache_dir() == tmp_path / "xdg" / "inerter" / "jit"


def test_a_damaged_entry_is_dropped(folder):
    jit_cache.cached_function(_step(), ["-O2"])
    (entry,) = folder.glob("*.so")
    entry.write_bytes(b"\0" * 100)                                   # truncated
    assert jit_cache.cached_function(_step(), ["-O2"]) is None
    assert not entry.exists()
    assert jit_cache.cached_function(_step(), ["-O2"]) is not None   # compiled again
