"""layout-opt: design and evaluation of accelerometer arrays for gyro-free inertial sensing.

The package face is lazy: ``import layout_opt.model`` (the pure numerical core) loads numpy only,
not the configuration layer (pydantic, PyYAML), CasADi or matplotlib.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

__all__ = ["Layout", "load_layout", "evaluate", "evaluate_model", "decoder", "lower_bounds", "__version__"]

_LAZY = {
    "load_layout": "layout_opt.config.layout_file",
    "Layout": "layout_opt.model",
    "evaluate": "layout_opt.model",
    "evaluate_model": "layout_opt.model",
    "decoder": "layout_opt.model",
    "lower_bounds": "layout_opt.model",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'layout_opt' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
