"""Four-post rig data: the ``inerter-rig/1`` session format, CSV import and the virtual rig.

- :mod:`inerter.rig.format`: :class:`RigSession` and its parts, :func:`read_rig` (validating
  reader for files from any tool), :func:`write_rig` (atomic, with provenance).
- :mod:`inerter.rig.importer`: a rig's text/CSV exports plus a YAML channel map -> a session.
- :mod:`inerter.rig.virtual`: the virtual four-post rig (simulated sessions).

The format is specified in ``docs/rig-format.md``.
"""

from inerter.rig.format import (
                                CHANNELS,
                                CORNERS,
                                MODES,
                                SCHEMA,
                                SWEEPS,
                                RigRun,
                                RigSession,
                                RigSetup,
                                RigStatic,
                                channel_name,
                                check_session,
                                detect_clipping,
                                read_rig,
                                session_summary,
                                write_rig,
)

__all__ = ["CHANNELS", "CORNERS", "MODES", "SCHEMA", "SWEEPS", "RigRun", "RigSession", "RigSetup",
           "RigStatic", "channel_name", "check_session", "detect_clipping", "read_rig",
           "session_summary", "write_rig"]
