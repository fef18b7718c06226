"""Checks of the arguments the Python layer handles itself (the native module checks the
numbers, integers, strings and paths it is given): every refusal is an
:class:`~stewart.InputError` naming the keyword argument and its value."""

from __future__ import annotations

import os
from typing import Any

from .errors import InputError

#: Characters of a value's ``repr`` kept in a message.
SHOWN_CHARS = 40


def shown(v: Any) -> str:
    """``repr(v)`` for a message, cut after :data:`SHOWN_CHARS` characters."""
    try:
        r = repr(v)
    except Exception:  # noqa: BLE001 - a broken __repr__ must not hide the real error
        r = "<unprintable>"
    if len(r) <= SHOWN_CHARS:
        return r
    return f"{r[:SHOWN_CHARS]}…({len(r)} chars)"


def fspath(name: str, v: Any) -> str:
    """A ``str`` or an :class:`os.PathLike` whose ``__fspath__`` gives a ``str``, as text
    (bytes paths are refused, as every other type)."""
    if isinstance(v, str):
        return v
    if isinstance(v, os.PathLike):
        p = os.fspath(v)
        if isinstance(p, str):
            return p
        raise InputError(
            f"{name} = {shown(v)} must be a path (a str or an os.PathLike[str]): "
            f"its __fspath__ gives {type(p).__name__}"
        )
    raise InputError(
        f"{name} = {shown(v)} must be a path (a str or an os.PathLike[str]), not {type(v).__name__}"
    )
