"""Compiled RK4 steps kept on disk between runs, keyed by their C source.

casadi's own just-in-time compilation (``"jit": True``) writes the C code of a Function, runs
the system compiler and loads the shared object, every time: for the lap's two RK4 steps and
their reverse derivatives ~5 s per MLOA lap (session 28, generic formula car), which a batch of
laps of one car (the test suite, a Makefile pipeline re-run, decide's two lanes per candidate)
pays again and again for the same code.  Here the step and its first reverse derivative
(``adj1_<name>``, which casadi's external functions look up by that name) are generated into one
C file, compiled once with the same two commands casadi's shell compiler runs (``gcc FLAGS -fPIC
-c``, then ``gcc -shared``) and loaded with :func:`casadi.external`.  The file's name is the
sha256 of the source, the flags, the compiler's version, casadi's version and the machine, so a
changed car, setting or toolchain is a new entry, never a stale one.  A new entry is written
under a temporary name and renamed into place (two processes compiling the same step at once
both succeed).  Entries are touched on use and the least recently used go past
:data:`MAX_ENTRIES`.

``INERTER_JIT_CACHE``: the cache folder (default ``$XDG_CACHE_HOME/inerter/jit``, else
``~/.cache/inerter/jit``); ``off`` turns the cache off (casadi's own jit in a temporary folder,
as before session 28).  A folder that cannot be written falls back to the same.
"""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

import casadi as ca

#: most compiled steps kept (a lap's two steps are ~0.3 MB each; set-ups differ by constants in the
#: code, so every set-up decide drives is an entry of its own)
MAX_ENTRIES = 200

ENV = "INERTER_JIT_CACHE"


def cache_dir() -> Path | None:
    """The cache folder, or None when ``INERTER_JIT_CACHE=off``."""
    raw = os.environ.get(ENV, "").strip()
    if raw.lower() in ("off", "0", "false", "no"):
        return None
    if raw:
        return Path(raw).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "inerter" / "jit"


def compiler() -> str | None:
    """The C compiler casadi's shell compiler would call (``gcc``, else ``cc``), or None."""
    return shutil.which("gcc") or shutil.which("cc")


@lru_cache(maxsize=4)
def _compiler_version(cc: str) -> str:
    try:
        out = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30, check=False)
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def source(F: ca.Function) -> str:
    """C code of ``F`` and of its first reverse derivative ``adj1_<name>`` (one file)."""
    cg = ca.CodeGenerator(f"{F.name()}.c")
    cg.add(F)
    cg.add(F.reverse(1))
    return cg.dump()


def _key(src: str, flags: list[str], cc: str) -> str:
    h = hashlib.sha256()
    for part in (src, " ".join(flags), _compiler_version(cc), ca.__version__, platform.machine(),
                 platform.system()):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:32]


def _compile(src: str, flags: list[str], cc: str, target: Path) -> None:
    """``src`` compiled to the shared object ``target`` (written under a temporary name, then renamed)."""
    with tempfile.TemporaryDirectory(prefix="build_", dir=target.parent) as tmp:
        c_file, o_file, so_file = (os.path.join(tmp, f"step.{ext}") for ext in ("c", "o", "so"))
        Path(c_file).write_text(src)
        commands = ([cc, *flags, "-fPIC", "-c", c_file, "-o", o_file],
                    [cc, o_file, "-o", so_file, "-shared"])
        for cmd in commands:
            out = subprocess.run(cmd, capture_output=True, text=True, check=False)
            if out.returncode != 0:
                raise RuntimeError(f"{' '.join(cmd[:2])} failed: {out.stderr.strip()[:500]}")
        os.replace(so_file, target)


def _prune(folder: Path, keep: Path) -> None:
    entries = sorted(folder.glob("*.so"), key=lambda p: p.stat().st_mtime if p.exists() else 0.0)
    for old in entries[:max(len(entries) - MAX_ENTRIES, 0)]:
        if old != keep:
            old.unlink(missing_ok=True)


def cached_function(F: ca.Function, flags: list[str]) -> ca.Function | None:
    """``F`` compiled (with its reverse derivative) from the cache, compiling it there when new.

    Returns None when the cache is off, there is no compiler or the folder cannot be written: the
    caller then uses casadi's own jit.  The returned Function has ``F``'s name, inputs and outputs
    and the same numbers (the same code through the same compiler commands).
    """
    folder, cc = cache_dir(), compiler()
    if folder is None or cc is None:
        return None
    src = source(F)
    target = folder / f"{F.name()}_{_key(src, flags, cc)}.so"
    try:
        if target.exists():
            os.utime(target)
        else:
            folder.mkdir(parents=True, exist_ok=True)
            _compile(src, flags, cc, target)
            _prune(folder, target)
    except OSError:
        return None
    try:
        return ca.external(F.name(), str(target))
    except RuntimeError:          # not a loadable library (truncated by a full disk, say): drop it
        target.unlink(missing_ok=True)
        return None
