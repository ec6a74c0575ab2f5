"""The inerter command line: a thin typer skin over the library."""
