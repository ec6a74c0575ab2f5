"""A caching C compiler for casadi's just-in-time compilation of the lap's RK4 steps.

casadi's jit (``"jit": True``, the ``shell`` compiler) writes the C code of a Function and of
each derivative it needs, runs ``CC FLAGS -fPIC -c file.c -o file.o`` and ``CC file.o -o
file.so -shared`` and loads the library, every time: for the lap's two RK4 steps and their
reverse derivatives ~5 s per MLOA lap (session 28, generic formula car), which a batch of laps
of one car (the test suite, a Makefile pipeline re-run, decide's two lanes per candidate) pays
again and again for the same code.  :func:`compiler_option` hands casadi this file as its
compiler: the compile step's object file is looked up by the sha256 of the C source, the flags,
the compiler's version and the machine (a changed car, setting or toolchain is a new entry,
never a stale one) and compiled only when new; the link step is the compiler's own.  casadi's
code, its loading and its numbers are unchanged: the same object code either way.

A new entry is written under a temporary name and renamed into place (two processes compiling
the same step at once both succeed); entries are touched on use, and the least recently used go
past :data:`MAX_ENTRIES`.  ``INERTER_JIT_CACHE``: the cache folder (default
``$XDG_CACHE_HOME/inerter/jit``, else ``~/.cache/inerter/jit``); ``off``: no cache (the compiler
runs every time, as before session 28).  A folder that cannot be written means the same.

Run as ``python .../jit_cache.py ARGS...`` (what casadi calls), it is that compiler.  Pure
standard library, so the call costs a Python start-up, not an import of casadi.
"""

from __future__ import annotations

import hashlib
import os
import platform
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

#: most object files kept (a lap's steps and their reverse derivatives are four, ~0.2 MB each;
#: set-ups differ by constants in the code, so every set-up decide drives adds its own)
MAX_ENTRIES = 400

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
    """The C compiler casadi's shell compiler calls by default (``gcc``, else ``cc``), or None."""
    return shutil.which("gcc") or shutil.which("cc")


def compiler_option() -> dict:
    """casadi ``jit_options`` entry that makes this module the compiler (``{}``: the cache is off,
    its folder cannot be written or there is no compiler)."""
    folder, cc = cache_dir(), compiler()
    if folder is None or cc is None:
        return {}
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return {}
    if not os.access(folder, os.W_OK):
        return {}
    # the file itself, not ``-m``: it needs only the standard library, so it runs whether or not
    # this interpreter's child finds the package (a source tree on ``sys.path`` only, say)
    return {"compiler": f"{shlex.quote(sys.executable)} {shlex.quote(os.path.abspath(__file__))}"}


def _compiler_version(cc: str) -> str:
    try:
        return subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30,
                              check=False).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def entry_key(source: bytes, flags: list[str], cc: str) -> str:
    """Cache key of one compile step: the C source, the flags, the compiler and the machine."""
    h = hashlib.sha256()
    for part in (source, " ".join(flags).encode(), _compiler_version(cc).encode(),
                 platform.machine().encode(), platform.system().encode()):
        h.update(part)
        h.update(b"\0")
    return h.hexdigest()[:32]


def _prune(folder: Path, keep: Path) -> None:
    def age(p: Path) -> float:
        try:
            return p.stat().st_mtime
        except OSError:
            return 0.0
    entries = sorted(folder.glob("*.o"), key=age)
    for old in entries[:max(len(entries) - MAX_ENTRIES, 0)]:
        if old != keep:
            old.unlink(missing_ok=True)


def main(argv: list[str]) -> int:
    """The compiler casadi calls: a compile step (``-c SRC.c -o OBJ``) from the cache when it
    holds the object, else compiled and stored; any other step is the real compiler's."""
    cc, folder = compiler(), cache_dir()
    if cc is None:
        print("inerter jit cache: no C compiler (gcc or cc) on the PATH", file=sys.stderr)
        return 127
    sources = [a for a in argv if a.endswith(".c")]
    if folder is None or "-c" not in argv or "-o" not in argv or len(sources) != 1:
        return subprocess.call([cc, *argv])
    obj = argv[argv.index("-o") + 1]
    flags = [a for a in argv if a not in (sources[0], obj)]
    entry = folder / f"{entry_key(Path(sources[0]).read_bytes(), flags, cc)}.o"
    if entry.exists():
        shutil.copyfile(entry, obj)
        os.utime(entry)
        return 0
    rc = subprocess.call([cc, *argv])
    if rc == 0:
        tmp = entry.with_name(f"{entry.name}.{os.getpid()}.tmp")
        try:
            shutil.copyfile(obj, tmp)
            os.replace(tmp, entry)
            _prune(folder, entry)
        except OSError:           # an unwritable or full cache costs the next run a compilation
            tmp.unlink(missing_ok=True)
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
