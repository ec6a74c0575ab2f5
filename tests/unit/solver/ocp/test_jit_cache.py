"""The caching compiler of casadi's jit: an object file per distinct C source, the same numbers."""

import casadi as ca
import numpy as np
import pytest

from inerter.solver.ocp import jit_cache

pytestmark = pytest.mark.skipif(jit_cache.compiler() is None, reason="no C compiler")

C_SOURCE = "double twice(double x) { return %s * x; }\n"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    d.mkdir()
    monkeypatch.setenv(jit_cache.ENV, str(d))
    return d


def _compile(tmp_path, factor: str, name: str = "a") -> tuple[int, bytes]:
    src = tmp_path / f"{name}.c"
    src.write_text(C_SOURCE % factor)
    obj = tmp_path / f"{name}.o"
    rc = jit_cache.main(["-O2", "-fPIC", "-c", str(src), "-o", str(obj)])
    return rc, obj.read_bytes() if obj.exists() else b""


def test_a_compile_step_is_compiled_once_and_then_copied(folder, tmp_path, monkeypatch):
    rc, first = _compile(tmp_path, "2.0")
    assert rc == 0 and first
    (entry,) = folder.glob("*.o")
    assert entry.read_bytes() == first
    assert [p.name for p in folder.iterdir()] == [entry.name]      # no temporary leftovers

    def no_compiler(cmd, *a, **k):
        raise AssertionError(f"the compiler ran again: {cmd}")
    monkeypatch.setattr(jit_cache.subprocess, "call", no_compiler)
    rc, again = _compile(tmp_path, "2.0", name="b")                # same code, another file name
    assert rc == 0 and again == first


def test_other_code_or_flags_are_new_entries_and_the_oldest_go(folder, tmp_path, monkeypatch):
    monkeypatch.setattr(jit_cache, "MAX_ENTRIES", 2)
    _compile(tmp_path, "2.0")
    _compile(tmp_path, "3.0")
    assert len(list(folder.glob("*.o"))) == 2
    src = tmp_path / "a.c"
    src.write_text(C_SOURCE % "2.0")
    assert jit_cache.main(["-O1", "-fPIC", "-c", str(src), "-o", str(tmp_path / "c.o")]) == 0
    assert len(list(folder.glob("*.o"))) == 2                      # the least recently used went


def test_a_failed_compilation_is_not_stored_and_other_steps_pass_through(folder, tmp_path):
    bad = tmp_path / "bad.c"
    bad.write_text("this is not C\n")
    assert jit_cache.main(["-O2", "-fPIC", "-c", str(bad), "-o", str(tmp_path / "bad.o")]) != 0
    assert list(folder.glob("*")) == []
    _compile(tmp_path, "2.0")
    so = tmp_path / "a.so"
    assert jit_cache.main([str(tmp_path / "a.o"), "-o", str(so), "-shared"]) == 0     # the link
    assert so.exists() and len(list(folder.glob("*.o"))) == 1


def test_casadis_jit_through_the_cache_gives_the_same_numbers(folder, tmp_path):
    """The cache only decides whether the compiler runs: casadi's code, library and numbers
    are its own (a toy step, forward and reverse, against the same jit without the cache)."""
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p")
    y = ca.vertcat(ca.sin(x[0] * p) * ca.exp(-x[1]), ca.atan(x[1]) + x[0] ** 2 / (1 + p * p))

    def build(extra, sub):
        d = tmp_path / sub
        d.mkdir()
        opts = {"flags": ["-O2"], "directory": f"{d}/", **extra}
        return ca.Function("toy", [x, p], [y], {"jit": True, "compiler": "shell", "jit_name": "jit_toy",
                                                "jit_cleanup": True, "jit_options": opts})
    option = jit_cache.compiler_option()
    assert option["compiler"].endswith("jit_cache.py")
    cached, plain = build(option, "one"), build({}, "two")
    args = ([0.4, -0.7], 1.3)
    np.testing.assert_array_equal(np.asarray(cached(*args)), np.asarray(plain(*args)))
    out, seed = cached(*args), [0.3, -1.1]
    for a, b in zip(cached.reverse(1)(*args, out, seed), plain.reverse(1)(*args, out, seed), strict=True):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    n = len(list(folder.glob("*.o")))
    assert n == 2                                                  # the function and its reverse
    again = build(option, "three")
    again.reverse(1)(*args, out, seed)
    assert len(list(folder.glob("*.o"))) == n                      # both from the cache


def test_off_or_unwritable_means_no_cache(tmp_path, monkeypatch):
    monkeypatch.setenv(jit_cache.ENV, "off")
    assert jit_cache.cache_dir() is None and jit_cache.compiler_option() == {}
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(jit_cache.ENV, str(blocker / "jit"))
    assert jit_cache.compiler_option() == {}
    monkeypatch.delenv(jit_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert jit_cache.cache_dir() == tmp_path / "xdg" / "inerter" / "jit"
