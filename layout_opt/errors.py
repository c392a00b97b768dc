"""User-facing errors: one readable line naming the file and the key path."""

from __future__ import annotations

import math
import sys

__all__ = ["InputError", "format_key_path", "short_repr", "input_warning", "REPR_LIMIT"]

REPR_LIMIT = 200  # characters of an input value quoted in a message


def format_key_path(loc: tuple | list) -> str:
    """('accelerometers', 3, 'axis') -> 'accelerometers[3].axis'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def short_repr(value: object, limit: int = REPR_LIMIT) -> str:
    """``repr(value)`` for messages, at most ``limit`` characters, without walking a huge value.

    Containers show their first items only (and nest at most a few levels), long strings and integers
    are cut in the middle; the cost is bounded whatever the value is (a value built from YAML aliases
    can stand for billions of items).
    """
    text = _repr(value, 0, limit)
    return text if len(text) <= limit else text[: limit - 3] + "..."


_ITEMS = 12  # container items shown
_LEVELS = 4  # container nesting shown


def _repr(x: object, level: int, limit: int) -> str:
    if isinstance(x, bool) or x is None or isinstance(x, float):
        return repr(x)
    if isinstance(x, int):
        if x.bit_length() > 14000:  # beyond Python's int -> str limit (4300 digits)
            return f"<an integer of about {int(x.bit_length() * math.log10(2)) + 1} digits>"
        s = str(x)
        digits = len(s.lstrip("-"))
        return s if digits <= 40 else f"{s[:21]}...{s[-6:]} ({digits} digits)"
    if isinstance(x, str):
        return repr(x) if len(x) <= limit else repr(x[:limit]) + f"... ({len(x)} characters)"
    if isinstance(x, (list, tuple, set, frozenset, dict)):
        open_, close = {list: "[]", tuple: "()", dict: "{}"}.get(type(x), "{}")  # type: ignore[arg-type]
        if not x:
            return repr(type(x)()) if not isinstance(x, (list, tuple, dict)) else open_ + close
        if level >= _LEVELS:
            return open_ + "..." + close
        if isinstance(x, dict):
            items = [f"{_repr(k, level + 1, limit)}: {_repr(v, level + 1, limit)}"
                     for k, v in _first(x.items())]
        else:
            items = [_repr(v, level + 1, limit) for v in _first(x)]
        if len(x) > _ITEMS:
            items.append(f"... ({len(x)} items)")
        body = ", ".join(items)
        if isinstance(x, tuple) and len(x) == 1:
            body += ","
        return open_ + body + close
    text = repr(x)
    return text if len(text) <= limit else text[:limit] + "..."


def _first(iterable):
    out = []
    for item in iterable:
        if len(out) == _ITEMS:
            break
        out.append(item)
    return out


def input_warning(message: str, *, file: str | None = None, key: str | None = None) -> None:
    """One line on stderr about input that is accepted but probably not meant: ``layout-opt: warning: ...``."""
    parts = [p for p in (file, key) if p]
    print("layout-opt: warning: " + ": ".join([*parts, message]), file=sys.stderr)


class InputError(Exception):
    """Bad user input (a file, a key, a value); the CLI prints ``str(err)`` alone and exits 2.

    Parameters
    ----------
    message : str
        What was expected and what was found.
    file : str, optional
        The file the input came from.
    key : str, optional
        Key path inside the file, e.g. ``accelerometers[3].axis``.
    """

    def __init__(self, message: str, *, file: str | None = None, key: str | None = None):
        self.message = message
        self.file = file
        self.key = key
        super().__init__(self.__str__())

    def __str__(self) -> str:
        parts = [p for p in (self.file, self.key) if p]
        return ": ".join([*parts, self.message])
