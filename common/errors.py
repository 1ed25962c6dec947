"""Named errors: bad input and refused outputs. Each message names the field or file,
the value and what is allowed; the command lines print it as one paragraph and exit 2."""
from __future__ import annotations

_UNSET = object()


class NamedError(Exception):
    """Base of the errors that are the user's to fix (exit status 2, no traceback)."""


class ConfigError(NamedError, ValueError):
    """A configuration value (or an input file it names) is missing, malformed or out of range.

    ``ConfigError(field, value, allowed)`` reads "``field = value``: must be ``allowed``" and
    keeps the pieces as ``field``, ``value`` and ``allowed``; ``ConfigError(message)`` takes
    a message that already names them. The one error class of the DEM, FEM and workflow
    configs.
    """

    def __init__(self, field: str, value=_UNSET, allowed: str | None = None):
        if value is _UNSET:
            self.field, self.value, self.allowed = None, None, None
            super().__init__(field)
            return
        self.field, self.value, self.allowed = field, value, allowed
        super().__init__(f"{field} = {value!r}: must be {allowed}")


class OutputError(NamedError, OSError):
    """An output cannot (or may not) be written; nothing was written."""


class OutputExistsError(OutputError, FileExistsError):
    """The output exists and overwriting was not requested."""

    def __init__(self, path):
        super().__init__(f"output {path} exists; refusing to overwrite it "
                         "(pass --force / overwrite=True to replace it)")
        self.path = path


class DiskFullError(OutputError):
    """The output does not fit on its filesystem."""

    def __init__(self, path, needed: int, available: int | None, detail: str = ""):
        avail = "unknown" if available is None else f"{available} bytes"
        super().__init__(f"output {path}: not enough space to write it: needs {needed} bytes, "
                         f"{avail} available{detail}; nothing was written")
        self.path, self.needed, self.available = path, needed, available
