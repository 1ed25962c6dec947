"""Errors raised for bad user input."""
from __future__ import annotations


class ConfigError(ValueError):
    """A configuration (or call) parameter is invalid.

    The message names the field path (e.g. ``mesh.h``), the offending value and
    what is allowed; the pieces are kept as ``field``, ``value`` and ``allowed``.
    """

    def __init__(self, field: str, value, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r}: must be {allowed}")
