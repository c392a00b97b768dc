"""User-facing errors: one readable line naming the file and the key path."""

from __future__ import annotations

__all__ = ["InputError", "format_key_path"]


def format_key_path(loc: tuple | list) -> str:
    """('accelerometers', 3, 'axis') -> 'accelerometers[3].axis'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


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
