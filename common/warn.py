"""Warnings about accepted but suspicious input: printed, and recorded in the output.

``warn(msg)`` issues an :class:`InputWarning` (the command lines print it as one
``warning:`` line) and keeps it until the next output's attributes take it
(:func:`common.provenance.attrs` stores them as the JSON list ``warnings``). The log is
cleared when a config is resolved, so a run records only its own warnings.
"""
from __future__ import annotations

import warnings

_log: list[str] = []


class InputWarning(UserWarning):
    """Input that was accepted but that the user should know about."""


def warn(msg: str):
    _log.append(msg)
    warnings.warn(msg, InputWarning, stacklevel=3)


def reset():
    _log.clear()


def drain() -> list[str]:
    out = list(_log)
    _log.clear()
    return out
