"""Config loading: YAML -> validated, SI-valued nodes."""

from inerter.config.node import ConfigNode, load_yaml, read_text, sha256_text
from inerter.config.units import to_si

__all__ = ["ConfigNode", "load_yaml", "read_text", "sha256_text", "to_si"]
