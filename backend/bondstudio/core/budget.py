"""Work budgets: a deadline that analysis and simulation check, and that a caller can cancel.

A :class:`Deadline` is the moment some work must stop by, plus a cancel flag (set when the
client that asked for the work has gone, or a study was given up). Two kinds of code read it:

* the analysis stages (flattening, causality, equations, compiling) call :func:`checkpoint` in
  their loops; it reads the deadline of the current context (:func:`working_within`) and raises
  :class:`WorkStopped` once it has passed or been cancelled. Without a deadline it costs one
  context-variable read and does nothing, so the CLI and scripts run as before;
* the compiled right-hand side compares ``clock() > deadline`` at every call
  (``CompiledSystem.make(p, deadline)``): a Deadline compares as its moment, and as already
  passed once cancelled, so it can stand in for the float there.
"""

from __future__ import annotations

import contextvars
import math
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

#: Codes of the two reasons work stops (the diagnostics and problems carry them).
ANALYSIS_BUDGET = "analysis-budget"
CLIENT_GONE = "client-gone"


class WorkStopped(Exception):
    """Work stopped at a checkpoint: past its budget (``analysis-budget``) or cancelled."""

    def __init__(self, code: str, seconds: float):
        self.code = code
        self.seconds = seconds
        super().__init__(f"{code} after {seconds:.3g} s")


class Deadline:
    """A moment on ``time.perf_counter``'s clock, and a cancel flag shared with other deadlines."""

    def __init__(self, seconds: float = math.inf, cancel: threading.Event | None = None):
        self.start = time.perf_counter()
        self.at = self.start + seconds if seconds and math.isfinite(seconds) else math.inf
        self.seconds = seconds
        self.cancel = cancel if cancel is not None else threading.Event()

    @classmethod
    def until(cls, at: float, cancel: threading.Event) -> Deadline:
        """A deadline at the moment ``at`` (``time.perf_counter``'s clock) with this cancel flag."""
        deadline = cls(math.inf, cancel)
        deadline.at = float(at)
        return deadline

    def within(self, seconds: float | None) -> Deadline:
        """A deadline ``seconds`` from now (no limit for None) that shares this one's cancel flag."""
        return Deadline(math.inf if seconds is None else seconds, self.cancel)

    @property
    def cancelled(self) -> bool:
        return self.cancel.is_set()

    def passed(self, now: float | None = None) -> bool:
        """True once the moment has come or the work was cancelled."""
        return self.cancel.is_set() or (now if now is not None else time.perf_counter()) > self.at

    def __lt__(self, now: float) -> bool:  # ``clock() > deadline`` in the compiled right-hand side
        return self.passed(now)

    def __gt__(self, now: float) -> bool:  # ``clock() < deadline``
        return not self.passed(now)

    def __float__(self) -> float:
        return -math.inf if self.cancel.is_set() else self.at

    def check(self) -> None:
        """Raise WorkStopped when the work must stop."""
        if self.cancel.is_set():
            raise WorkStopped(CLIENT_GONE, time.perf_counter() - self.start)
        if time.perf_counter() > self.at:
            raise WorkStopped(ANALYSIS_BUDGET, time.perf_counter() - self.start)


_CURRENT: contextvars.ContextVar[Deadline | None] = contextvars.ContextVar("bondstudio_deadline", default=None)


def current() -> Deadline | None:
    """The deadline of the work in progress in this context, if any."""
    return _CURRENT.get()


@contextmanager
def working_within(deadline: Deadline | None) -> Iterator[Deadline | None]:
    """Make ``deadline`` the one :func:`checkpoint` reads in this block (None: no limit)."""
    token = _CURRENT.set(deadline)
    try:
        yield deadline
    finally:
        _CURRENT.reset(token)


def checkpoint() -> None:
    """Stop here (WorkStopped) when the current work's deadline has passed or it was cancelled."""
    deadline = _CURRENT.get()
    if deadline is not None:
        deadline.check()


__all__ = ["ANALYSIS_BUDGET", "CLIENT_GONE", "Deadline", "WorkStopped", "checkpoint", "current", "working_within"]
