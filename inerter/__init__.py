"""inerter: racing-car suspension design with inerters, from rig data to lap time."""

__version__ = "0.1.0"
