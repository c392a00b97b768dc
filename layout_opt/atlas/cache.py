"""The atlas's cell store on disk: one JSON file per finished cell, named by the cell's key, written atomically.

``<dir>/<key>.json`` holds :meth:`~.cell.CellResult.to_dict` (non-finite numbers as null). A file is
written through a temporary file and a rename (:func:`layout_opt.io.atomic_write_text`), so a run killed at
any moment leaves every file either complete or absent; a file that does not parse, or whose key does not
match its name, is ignored (the cell is computed again) and reported by :meth:`DirectoryStore.bad`.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..io import atomic_write_text, dump_json
from .cell import CellResult

__all__ = ["DirectoryStore"]


class DirectoryStore:
    """Finished cells as JSON files in ``directory`` (created on the first put)."""

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        self.bad: list[Path] = []

    def path(self, key: str) -> Path:
        return self.directory / f"{key}.json"

    def get(self, key: str) -> CellResult | None:
        p = self.path(key)
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
            if data.get("key") != key:
                raise ValueError("key mismatch")
            return CellResult.from_dict(data)
        except FileNotFoundError:
            return None
        except (OSError, ValueError, TypeError, AttributeError):
            self.bad.append(p)
            return None

    def put(self, result: CellResult) -> None:
        atomic_write_text(self.path(result.key), dump_json(result.to_dict()))

    def keys(self) -> list[str]:
        return sorted(p.stem for p in self.directory.glob("*.json")) if self.directory.is_dir() else []
