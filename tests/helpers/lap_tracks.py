"""Small circuits for lap-time tests (built from segments, no files)."""

from inerter.config import ConfigNode


def small_oval():
    """A 490 m oval: two 150 m straights, two 180 deg corners of 30 m radius, 9 m wide."""
    from inerter.track.segments import track_from_segments
    node = ConfigNode({
        "name": "small oval", "closed": True, "ds": "1 m", "width": "9 m",
        "start": {"x": "0 m", "y": "0 m", "heading": "0 deg"},
        "segments": [
            {"name": "front", "type": "straight", "length": "150 m"},
            {"name": "east", "type": "arc", "radius": "30 m", "angle": "180 deg", "turn": "left"},
            {"name": "back", "type": "straight", "length": "150 m"},
            {"name": "west", "type": "arc", "radius": "30 m", "angle": "180 deg", "turn": "left"},
        ],
        "closure": {"adjust": ["back.length", "west.angle"]},
    }, "small_oval.yaml")
    return track_from_segments(node)
