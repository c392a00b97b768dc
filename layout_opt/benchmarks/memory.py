"""Run one benchmark item in a fresh Python process and measure its peak memory.

Every item runs in its own child interpreter (``python -m layout_opt.benchmarks.memory``), so one
item's allocations, caches and imports neither inflate another's figures nor slow its timings. The
child reports, besides the item's own result:

``rss_baseline_mib``
    max RSS of the child (``resource.getrusage(RUSAGE_SELF).ru_maxrss``) after importing numpy, scipy,
    casadi, nlopt and the item's module, before the item runs: interpreter plus libraries.
``rss_peak_mib``
    max RSS of the child when the item has finished (the high-water mark of the whole process).
``rss_item_mib``
    ``rss_peak_mib - rss_baseline_mib``: how far the item raised the high-water mark (what it needs
    above the loaded libraries; memory freed and reused inside the item is counted once).
``children_rss_peak_mib``
    the largest max RSS among the child's own terminated children (``RUSAGE_CHILDREN``: the sweep's
    worker processes); 0 when the item starts none.
``tracemalloc_peak_mib``
    peak of the allocations traced by :mod:`tracemalloc` (Python objects and numpy buffers, not the
    C++ heaps of CasADi, IPOPT or NLopt) during the item's *memory probe*: a separate, smaller re-run
    after the timed run (tracing slows Python down, so it never overlaps a timing). ``None`` when the
    item has no probe.

``ru_maxrss`` is in KiB on Linux (bytes on macOS; converted accordingly).
"""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
import tempfile
import time

__all__ = ["run_isolated", "max_rss_mib", "resolve"]

_MIB = 1024.0 * 1024.0


def max_rss_mib(who: int | None = None) -> float:
    """``ru_maxrss`` of this process (or ``resource.RUSAGE_CHILDREN``) in MiB."""
    import resource

    ru = resource.getrusage(resource.RUSAGE_SELF if who is None else who).ru_maxrss
    return ru / _MIB if sys.platform == "darwin" else ru / 1024.0


def resolve(target: str):
    """The callable named ``"package.module:function"``."""
    mod, _, name = target.partition(":")
    if not name:
        raise ValueError(f"expected 'module:function', got {target!r}")
    return getattr(importlib.import_module(mod), name)


def _child(request: dict) -> dict:
    import resource
    import tracemalloc

    import casadi  # noqa: F401  (the libraries belong to the baseline, not to the item)
    import nlopt  # noqa: F401
    import numpy  # noqa: F401
    import scipy.optimize  # noqa: F401

    fn = resolve(request["target"])
    probe = resolve(request["probe"]) if request.get("probe") else None
    baseline = max_rss_mib()
    t0 = time.perf_counter()
    result = fn(**request.get("kwargs", {}))
    wall = time.perf_counter() - t0
    peak = max_rss_mib()
    children = max_rss_mib(resource.RUSAGE_CHILDREN)
    tm_peak = None
    if probe is not None:
        tracemalloc.start()
        try:
            probe(**request.get("probe_kwargs", {}))
            tm_peak = tracemalloc.get_traced_memory()[1] / _MIB
        finally:
            tracemalloc.stop()
    mem = {
        "rss_baseline_mib": baseline,
        "rss_peak_mib": peak,
        "rss_item_mib": peak - baseline,
        "children_rss_peak_mib": children,
        "tracemalloc_peak_mib": tm_peak,
        "probe": request.get("probe"),
    }
    return {"result": result, "memory": mem, "wall_s": wall}


def run_isolated(target: str, *, kwargs: dict | None = None, probe: str | None = None,
                 probe_kwargs: dict | None = None, timeout: float | None = None,
                 env: dict[str, str] | None = None) -> dict:
    """Run ``target(**kwargs)`` (a ``"module:function"`` returning a JSON-able dict) in a fresh process.

    Returns ``{"result": <its dict>, "memory": {...} (module docstring), "wall_s": <seconds>}``.
    The child's own stdout/stderr (e.g. CasADi warnings) is captured, not shown; a failing child
    raises RuntimeError with the tail of its stderr. ``env``: variables added to the child's environment.
    """
    request = {"target": target, "kwargs": kwargs or {}, "probe": probe, "probe_kwargs": probe_kwargs or {}}
    fd, path = tempfile.mkstemp(prefix="layout-opt-bench-", suffix=".json")
    os.close(fd)
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "layout_opt.benchmarks.memory", json.dumps(request), path],
            capture_output=True, text=True, timeout=timeout, check=False, env={**os.environ, **(env or {})},
        )
        if proc.returncode != 0:
            tail = "\n".join(proc.stderr.strip().splitlines()[-15:])
            raise RuntimeError(f"benchmark item {target} failed (exit {proc.returncode}):\n{tail}")
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass


def _main(argv: list[str]) -> int:  # pragma: no cover - runs in the child process
    from ..io import dump_json

    request, path = json.loads(argv[0]), argv[1]
    out = _child(request)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(dump_json(out))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(_main(sys.argv[1:]))
