"""Shared test setup: the helper modules of ``tests/helpers`` (fixture builders used by several
test folders) are importable by name, e.g. ``from rig_sessions import short_config``."""

import os
import sys
import tempfile
from pathlib import Path

_HELPERS = str(Path(__file__).resolve().parent / "helpers")
if _HELPERS not in sys.path:
    sys.path.insert(0, _HELPERS)

# the MLOA's compiled RK4 steps (inerter.solver.ocp.jit_cache) are cached for the suite in the
# system's temporary folder, shared by the xdist workers, not in the user's ~/.cache
_JIT = Path(tempfile.gettempdir()) / f"inerter-jit-tests-{os.getuid()}"
os.environ.setdefault("INERTER_JIT_CACHE", str(_JIT))
