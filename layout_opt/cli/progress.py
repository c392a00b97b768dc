"""Progress of a long command on stderr: a bar with ETA on a terminal, a line every few seconds when piped.

One helper for every command that can run longer than a few seconds (optimize, sweep, pareto,
isolability)::

    with Progress(total, "optimize", unit="starts", enabled=not args.quiet) as bar:
        ...
        bar.update(done, note="best 1.224745")

On a terminal (stderr is a tty) the bar is redrawn in place (at most 10 times a second) as
``optimize [#########.........] 6/20 starts  30%  12 s, ETA 28 s  best 1.224745``. When stderr is not a
terminal (a pipe, a log file, CI) one plain line ``optimize: 6/20 starts (30%), 12 s elapsed, ETA 28 s; best
1.224745`` is written whenever ``interval`` seconds have passed since the last one, and a closing line
``optimize: 20/20 starts done in 41 s`` if any line was written (a run shorter than the interval stays
silent). The interval is 5 s, or ``LAYOUT_OPT_PROGRESS_INTERVAL`` seconds from the environment. A
heartbeat thread keeps both alive while one item runs long: the bar's clock is redrawn every second and a
line is written whenever ``interval`` seconds pass without one. The ETA assumes the remaining items take
as long on average as the finished ones.
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
from typing import TextIO

__all__ = ["Progress", "format_seconds", "DEFAULT_INTERVAL"]

DEFAULT_INTERVAL = 5.0  # [s] between two lines when stderr is not a terminal
_REDRAW = 0.1  # [s] between two redraws of the terminal bar
_WIDTH = 24


def format_seconds(t: float) -> str:
    """``42 s``, ``3 min 07 s``, ``1 h 02 min``."""
    if not math.isfinite(t):
        return "?"
    t = max(0.0, t)
    if t < 60:
        return f"{t:.0f} s"
    if t < 3600:
        return f"{int(t // 60)} min {int(t % 60):02d} s"
    return f"{int(t // 3600)} h {int(t % 3600 // 60):02d} min"


def _interval_from_env() -> float:
    raw = os.environ.get("LAYOUT_OPT_PROGRESS_INTERVAL")
    if raw is None:
        return DEFAULT_INTERVAL
    try:
        v = float(raw)
    except ValueError:
        return DEFAULT_INTERVAL
    return v if v >= 0 and math.isfinite(v) else DEFAULT_INTERVAL


class Progress:
    """Progress over ``total`` items (see the module docstring).

    Parameters
    ----------
    total : int
        Number of items (>= 1; 0 is treated as 1).
    label : str
        What is running (the command's name).
    unit : str
        What an item is ("starts", "problems", "points", "cells").
    enabled : bool
        False: print nothing (``--quiet``).
    stream : text stream, optional
        Default ``sys.stderr``.
    interval : float, optional
        [s] between lines when the stream is not a terminal (default: the environment's
        ``LAYOUT_OPT_PROGRESS_INTERVAL``, else 5).
    tty : bool, optional
        Force the terminal (True) or the line (False) style; default ``stream.isatty()``.
    clock : callable, optional
        Monotonic time in seconds (tests).
    heartbeat : bool
        Start the heartbeat thread (module docstring).
    """

    def __init__(self, total: int, label: str, *, unit: str = "", enabled: bool = True, stream: TextIO | None = None,
                 interval: float | None = None, tty: bool | None = None, clock=time.monotonic,
                 heartbeat: bool = True):
        self.total = max(int(total), 1)
        self.label = label
        self.unit = unit
        self.enabled = bool(enabled)
        self.stream = stream if stream is not None else sys.stderr
        self.interval = _interval_from_env() if interval is None else float(interval)
        if tty is None:
            try:
                tty = bool(self.stream.isatty())
            except (AttributeError, ValueError):
                tty = False
        self.tty = tty
        self.clock = clock
        self.start = clock()
        self.done = 0
        self.note = ""
        self.lines = 0  # plain lines written
        self._last_line = self.start
        self._last_draw = -math.inf
        self._drawn = False
        self._closed = False
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = None
        if self.enabled and heartbeat:
            self._thread = threading.Thread(target=self._beat, name=f"progress-{label}", daemon=True)
            self._thread.start()

    # -- the numbers --------------------------------------------------------------------------------
    def elapsed(self) -> float:
        return self.clock() - self.start

    def eta(self) -> float:
        """Seconds left: the mean time per finished item times the items left (inf before the first)."""
        if self.done <= 0:
            return math.inf
        return self.elapsed() / self.done * max(self.total - self.done, 0)

    def _count(self) -> str:
        return f"{self.done}/{self.total}" + (f" {self.unit}" if self.unit else "")

    def bar_text(self) -> str:
        frac = min(self.done / self.total, 1.0)
        fill = int(round(_WIDTH * frac))
        eta = "" if self.done >= self.total else f", ETA {format_seconds(self.eta())}"
        text = (f"{self.label} [{'#' * fill}{'.' * (_WIDTH - fill)}] {self._count()} {100 * frac:3.0f}%  "
                f"{format_seconds(self.elapsed())}{eta}")
        return text + (f"  {self.note}" if self.note else "")

    def line_text(self) -> str:
        frac = min(self.done / self.total, 1.0)
        eta = "" if self.done >= self.total else f", ETA {format_seconds(self.eta())}"
        text = f"{self.label}: {self._count()} ({100 * frac:.0f}%), {format_seconds(self.elapsed())} elapsed{eta}"
        return text + (f"; {self.note}" if self.note else "")

    # -- output -------------------------------------------------------------------------------------
    def update(self, done: int | None = None, *, note: str | None = None, force: bool = False) -> None:
        """Record progress (``done`` items finished, default one more) and show it if it is time."""
        with self._lock:
            self.done = self.done + 1 if done is None else int(done)
            if note is not None:
                self.note = note
            self._show(force)

    def _show(self, force: bool) -> None:
        if not self.enabled or self._closed:
            return
        now = self.clock()
        if self.tty:
            if force or self.done >= self.total or now - self._last_draw >= _REDRAW:
                self._write("\r" + self.bar_text() + "\033[K")
                self._drawn = True
                self._last_draw = now
        elif force or now - self._last_line >= self.interval:
            self._write(self.line_text() + "\n")
            self.lines += 1
            self._last_line = now

    def _beat(self) -> None:
        """Heartbeat: redraw the bar's clock every second, or write a line when ``interval`` passed silently."""
        step = 1.0 if self.tty else max(min(self.interval, 1.0), 0.05)
        while not self._stop.wait(step):
            with self._lock:
                if self.tty or self.clock() - self._last_line >= max(self.interval, 1.0):
                    self._show(False)

    def close(self) -> None:
        """End the bar (a newline on a terminal; a closing line when lines were written)."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        with self._lock:
            self._close()

    def _close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if not self.enabled:
            return
        if self.tty and self._drawn:
            self._write("\r" + self.bar_text() + "\033[K\n")
        elif not self.tty and self.lines:
            state = "done" if self.done >= self.total else "stopped"
            self._write(f"{self.label}: {self._count()} {state} in {format_seconds(self.elapsed())}\n")

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):  # a closed pipe must not end the computation
            self.enabled = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
