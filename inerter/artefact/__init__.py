"""Artefact I/O shared by every stage."""

from inerter.artefact.io import (
                                 SCHEMAS,
                                 file_sha256,
                                 provenance,
                                 read_artefact,
                                 read_tree,
                                 register_schema,
                                 write_artefact,
                                 write_tree,
)

__all__ = ["SCHEMAS", "file_sha256", "provenance", "read_artefact", "read_tree", "register_schema",
           "write_artefact", "write_tree"]
