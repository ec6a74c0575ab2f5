"""Tracks: centreline, heading, curvature and widths along the distance s; corners and straights;
segment-built circuits; racetrack-database import; vertical road profiles.

See docs/interfaces.md (section ``inerter.track``) for the API.
"""

from inerter.track.features import Corner, characteristics, find_corners, find_straights
from inerter.track.io import TRACK_LOADERS, load_raceline, load_track
from inerter.track.segments import SEGMENT_TYPES, SegmentLayout, track_from_segments
from inerter.track.track import DEFAULT_SMOOTHING_LENGTH, Track, from_centreline

__all__ = [
    "Corner", "DEFAULT_SMOOTHING_LENGTH", "SEGMENT_TYPES", "SegmentLayout", "TRACK_LOADERS", "Track",
    "characteristics", "find_corners", "find_straights", "from_centreline", "load_raceline", "load_track",
    "track_from_segments",
]
