"""Shared test setup: the helper modules of ``tests/helpers`` (fixture builders used by several
test folders) are importable by name, e.g. ``from rig_sessions import short_config``."""

import sys
from pathlib import Path

_HELPERS = str(Path(__file__).resolve().parent / "helpers")
if _HELPERS not in sys.path:
    sys.path.insert(0, _HELPERS)
