"""The watched right-hand side of LSODA's interval mode: the held relations' surfaces checked at
every evaluation, so that whole output intervals may be integrated in one call of the compiled
routine (no Python between its steps) and still no switch is stepped over.

A watched right-hand side (:func:`watched`, or the generated one of
:mod:`bondstudio.pipeline.watching`, which computes the surfaces in the same call) raises
``flag[0]`` when, at any evaluation, a held relation is on the side opposite to the one its mode
holds, *or near its surface*: ``|g| <= w + 2 |g - g_before|`` (tested as ``g^2 <= 2 w^2 +
8 (g - g_before)^2``, which holds wherever that does), where ``g_before`` is the surface at the
evaluation before (the corrector's last correction, or the change over the last step) and ``w``
the surface's change under a state error of the tolerances (:func:`floors`). Every step LSODA
accepts ends at a state within the corrector's last correction of the last evaluation at that
time, smaller than either term; so a relation whose truth flipped at any step's end raises the
flag, and the stepping loop then takes that interval again one step at a time
(:meth:`bondstudio.solving.lsoda.DirectLSODA.interval`), where each step's end is checked and a
crossing located as always.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

#: The floor is this many times the surface's change under one tolerance of every state.
FLOOR_SAFETY = 10.0
_POSITIVE = (">", ">=")


def floors(
    surfaces: Callable[[float, np.ndarray], Sequence[float]], x0: np.ndarray, rtol: float, atol: Any
) -> list[float]:
    """Each surface's change under a state error of ``atol + rtol |x0|`` in every state (its
    gradient by forward differences at ``x0``, in absolute values), times ``FLOOR_SAFETY`` and
    the square root of the number of states (the error test's norm is a root mean square)."""
    x0 = np.asarray(x0, dtype=float)
    n = x0.size
    weights = np.broadcast_to(np.asarray(atol, dtype=float), (n,)) + rtol * np.abs(x0)
    g0 = np.asarray(surfaces(0.0, x0), dtype=float)
    total = np.zeros_like(g0)
    with np.errstate(all="ignore"):
        for i in range(n):
            h = 1e-7 * (1.0 + abs(float(x0[i])))
            x = x0.copy()
            x[i] += h
            total += np.abs(np.asarray(surfaces(0.0, x), dtype=float) - g0) / h * weights[i]
    total = np.where(np.isfinite(total), total, math.inf)  # (a surface undefined nearby: always near)
    return (FLOOR_SAFETY * math.sqrt(max(n, 1)) * total).tolist()


def arm(ops: Sequence[str], modes: Sequence[float], floor: Sequence[float], sides: list[float], w2: list[float]):
    """``sides`` and ``w2`` of the watch for these modes: the side each held relation's mode
    keeps its surface on (+1, -1; 0 and -inf for a relation not held: sliding, or given up)."""
    for k, (op, m) in enumerate(zip(ops, modes)):
        if m < 0.0:
            sides[k], w2[k] = 0.0, -math.inf
        else:
            sides[k] = 1.0 if (m > 0.5) == (op in _POSITIVE) else -1.0
            w2[k] = 2.0 * floor[k] * floor[k]


def watched(
    rhs: Callable[[float, np.ndarray], Any],
    surfaces: Callable[[float, np.ndarray], Sequence[float]],
    sides: list[float],
    w2: list[float],
    flag: list[int],
    before: Sequence[float],
) -> Callable[[float, np.ndarray], Any]:
    """``rhs`` that also raises ``flag[0]`` (see the module's text), calling ``surfaces`` after it;
    ``before``: the surfaces at the run's start. It has ``rhs``'s ``calls`` and ``inputs``."""
    last = [float(v) for v in before]
    held = range(len(last))

    def fun(t: float, x: np.ndarray) -> Any:
        r = rhs(t, x)
        g = surfaces(t, x)
        for k in held:
            v = g[k]
            d = v - last[k]
            if not (sides[k] * v >= 0.0 and v * v > w2[k] + 8.0 * d * d):  # (NaN: raised too)
                flag[0] = 1
            last[k] = v
        return r

    for name in ("calls", "inputs"):
        if hasattr(rhs, name):
            setattr(fun, name, getattr(rhs, name))
    return fun


__all__ = ["FLOOR_SAFETY", "arm", "floors", "watched"]
