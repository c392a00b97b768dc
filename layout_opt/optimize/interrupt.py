"""Stopping a run on SIGINT / SIGTERM: one flag, honoured inside the solvers and between starts.

CasADi catches a ``KeyboardInterrupt`` raised inside IPOPT, logs it and returns as if the solve had
merely failed, so an optimiser loop that relies on Python's default SIGINT handler keeps running.
Here the signal handler records the signal and raises :class:`Interrupted` (a ``KeyboardInterrupt``)
only where Python code can receive it; inside a solver call (:func:`deferred`) it only records the
signal, the solver stops at its next iteration (IPOPT's iteration callback and NLopt's objective poll
:func:`requested`), and the adapter raises :class:`Interrupted` once the solver has returned.

The command line installs the handlers for a whole run (:func:`handlers`); a library user who did not
gets the same behaviour for SIGINT inside solver calls (:func:`deferred` installs the handler there
when Python's default one is in place). Only the first signal raises; later ones are recorded, so the
clean-up that the first one starts (terminating worker pools, writing the partial result) is not cut
short. Worker processes ignore SIGINT (:func:`worker_init`) and are terminated by their parent.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["Interrupted", "handlers", "deferred", "requested", "check", "reset", "worker_init", "exit_code"]

_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """The run was asked to stop by signal ``signum`` (SIGINT: Ctrl-C, SIGTERM: a kill / a scheduler)."""

    def __init__(self, signum: int = signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


_received: int | None = None  # the first stop signal of this run
_defer = 0  # depth of deferred() regions in the main thread


def _handler(signum, frame) -> None:
    global _received
    first = _received is None
    if first:
        _received = int(signum)
    if first and _defer == 0:
        raise Interrupted(signum)


def requested() -> int | None:
    """The stop signal received (``signal.SIGINT`` / ``signal.SIGTERM``), None if none."""
    return _received


def check() -> None:
    """Raise :class:`Interrupted` if a stop signal has been received."""
    if _received is not None:
        raise Interrupted(_received)


def reset() -> None:
    """Forget a received signal (a new run in the same process)."""
    global _received
    _received = None


def exit_code(default: int = 130) -> int:
    """128 + the signal number: 130 for SIGINT, 143 for SIGTERM (``default`` if none was received)."""
    return 128 + _received if _received is not None else default


@contextlib.contextmanager
def handlers() -> Iterator[None]:
    """Install the stop handlers for SIGINT and SIGTERM for the duration of a run (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    reset()
    old = {s: signal.signal(s, _handler) for s in _STOP_SIGNALS}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


@contextlib.contextmanager
def deferred(*, raise_on_exit: bool = True) -> Iterator[None]:
    """A region (a foreign solver call, a pool's start-up or clean-up) in which a stop signal is recorded,
    not raised.

    On leaving the region :func:`check` raises :class:`Interrupted` if a signal arrived (unless
    ``raise_on_exit`` is false: clean-up). Where Python's default SIGINT handler is installed (library
    use) the stop handler replaces it inside the region.
    """
    global _defer
    main = threading.current_thread() is threading.main_thread()
    if not main:  # signals are delivered to the main thread only
        yield
        return
    old = None
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        old = signal.signal(signal.SIGINT, _handler)
    _defer += 1
    try:
        yield
    finally:
        _defer -= 1
        if old is not None:
            signal.signal(signal.SIGINT, old)
    if old is not None and _received is not None:  # library use: raise once, like the default handler
        signum = _received
        reset()
        if raise_on_exit:
            raise Interrupted(signum)
    if raise_on_exit:
        check()


def worker_init() -> None:
    """Pool worker initialiser: ignore SIGINT (the parent stops the pool); SIGTERM keeps its default
    action, so ``Pool.terminate`` ends a worker at once and without a traceback."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
