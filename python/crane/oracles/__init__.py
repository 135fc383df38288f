"""The independent models of the plant the FMUs are checked against, and
the plant's true small-signal values (see crane's docstring)."""
