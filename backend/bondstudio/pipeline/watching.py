"""The switched right-hand side that also watches its relations' surfaces (LSODA's interval mode,
:mod:`bondstudio.solving.watch`): the straight-line code of ``CompiledSystem.make_switched``'s
``rhs`` with the surfaces computed in the same call (they share its assignments) and, before it
returns, ``_flag[0]`` raised when a held relation there is on the side opposite to its mode's
(``_s[k] g_k < 0``: ``_s[k]`` is +1 or -1, the side the mode holds, 0 for a relation not held) or
near its surface: ``g_k^2 <= _w2[k] + 8 (g_k - g_k before)^2`` (which holds wherever
``|g_k| <= w_k + 2 |g_k - g_k before|`` does, with ``_w2[k] = 2 w_k^2``; -inf for a relation not
held), or is NaN (the test is written as the negation of the quiet case). :func:`bondstudio.solving.watch.arm` sets ``_s`` and ``_w2`` from the modes. Printed from
the same checked trees as the switched code, compiled once per compiled system."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from bondstudio.core import expressions as ex
from bondstudio.pipeline import compiler as c
from bondstudio.pipeline.switching import HELD

_ATTRIBUTE = "_watching_make"  # (where the compiled maker is kept on the CompiledSystem)


def make_watched(
    compiled: c.CompiledSystem,
    parameters: tuple[float, ...],
    deadline: float,
    modes: list[float],
    calls: list[int],
    sides: list[float],
    margins: list[float],
    flag: list[int],
    before: Sequence[float],
) -> Callable[[float, Any], Any] | None:
    """The watched right-hand side (the same rates as ``make_switched``'s ``rhs`` with the same
    ``modes``; ``sides`` and ``margins`` are ``_s`` and ``_w2`` above), counting its calls in ``calls`` (that ``rhs``'s own list, so ``rhs_calls``
    counts both); None where the system has end stops (the loop steps those itself) or is large
    enough for the sparse form (whose rates a scalar copy would slow down)."""
    if compiled.inputs or compiled.fast_switched_rhs is not None:
        return None
    make = getattr(compiled, _ATTRIBUTE, None)
    if make is None:
        make = _compile(compiled)
        setattr(compiled, _ATTRIBUTE, make)
    return make(parameters, time.perf_counter, deadline, modes, calls, sides, margins, flag, list(before))


def source(compiled: c.CompiledSystem) -> str:
    """The printed source of the watched right-hand side's maker."""
    system = compiled.system
    switching = compiled.switching
    assert switching is not None  # (only a switched system has surfaces)
    slot = c._switched_slot(system, switching)  # noqa: SLF001 (the switched code's own slots)
    base = c._Slots(system)  # noqa: SLF001
    trees = switching.assignments
    rates = [system.key_of(st.rate) for st in system.states]
    keys = c._needed(system, rates, trees) | c._needed(system, sorted(switching.reads), trees)  # noqa: SLF001
    relations = switching.relations
    k = len(relations)
    g = [f"_g{i}" for i in range(k)]
    b = [f"_b{i}" for i in range(k)]
    terms = []
    for i, r in enumerate(relations):
        if r.op not in HELD:
            raise ValueError(f"not a held relation: {r.op!r}")
        terms.append(f"_s[{i}] * {g[i]} >= 0.0 and {g[i]} * {g[i]} > _w2[{i}] + 8.0 * _d{i} * _d{i}")
    state_names = [base(st.key) for st in system.states]
    lines = ["def _make(_p, _clock, _deadline, _m, _calls, _s, _w2, _flag, _before):"]
    lines += c._unpack([base("par:" + n) for n in system.parameters], "_p", "    ")  # noqa: SLF001
    lines += [f"    _guess{loop.index} = [0.0] * {len(loop.tears)}" for loop in system.loops if not loop.linear]
    lines += c._unpack(b, "_before", "    ")  # noqa: SLF001
    lines += ["    def rhs(t, _x):"]
    lines += [f"        nonlocal {', '.join(b)}"] if k else []
    lines += ["        _calls[0] += 1", "        if _clock() > _deadline:", "            raise _TimeBudgetExceeded()"]
    lines += c._unpack(state_names, "_x.tolist()", "        ")  # noqa: SLF001
    lines += c._body(system, slot, keys, "        ", assignments=trees)  # noqa: SLF001
    lines += [f"        {gi} = {ex.to_python(ex.sub(r.lhs, r.rhs), slot)}" for gi, r in zip(g, relations)]
    lines += [f"        _d{i} = {gi} - {bi}" for i, (gi, bi) in enumerate(zip(g, b))]
    lines += [f"        if not ({' and '.join(terms) or 'True'}):", "            _flag[0] = 1"]
    lines += [f"        {', '.join(b)} = {', '.join(g)}"] if k else []
    lines.append(f"        return [{', '.join(base(r) for r in rates)}]")
    lines += ["    rhs.calls = _calls", "    return rhs"]
    return "\n".join(lines) + "\n"


def _compile(compiled: c.CompiledSystem) -> Callable[..., Any]:
    return c._compiled_make(source(compiled), "<bondstudio watched rhs>", compiled.system)  # noqa: SLF001


__all__ = ["make_watched", "source"]
