"""Data sets as inputs: a column read at the current time, and the instants it bends or jumps.

A law that reads ``torque.tau`` is resolved (``bondstudio.pipeline.equations``) to the variable
``data:torque.tau``; the compiled right-hand side calls a lookup bound with that column's
samples (:meth:`Table.scalar`, or :meth:`Table.array` for the output pass), never anything of
the document's text. Between samples a column is a straight line (``linear``, as ``np.interp``)
or the last sample at or before t (``hold``); outside the span its first/last value (``hold``),
zero, or, with ``refuse``, a run past the span is refused before it starts (:func:`check_span`).

Where a column jumps (a held column's samples, a span's ends read as zero) the integrator must
not step over: :func:`breaks` lists those instants for the stepping loop, which ends each
integrator's span at the next one and starts afresh there.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.datasets import Dataset

#: The prefix of a data column's variable key: ``data:NAME.COLUMN``.
PREFIX = "data:"


def data_key(dataset: str, column: str) -> str:
    return f"{PREFIX}{dataset}.{column}"


@dataclass(frozen=True)
class Table:
    """One column of a data set, ready to be read at any time."""

    dataset: str
    column: str
    time: tuple[float, ...]
    values: tuple[float, ...]
    interpolation: str
    outside: str

    @classmethod
    def of(cls, name: str, dataset: Dataset, column: str) -> Table:
        return cls(
            name,
            column,
            tuple(dataset.time),
            tuple(dataset.columns[column].values),
            dataset.interpolation,
            dataset.outside,
        )

    @property
    def key(self) -> str:
        return data_key(self.dataset, self.column)

    def scalar(self):
        """``read(t)``: the column at time t (a Python float), for the compiled right-hand side."""
        times, values = list(self.time), list(self.values)
        first, last = times[0], times[-1]
        v_first, v_last = (values[0], values[-1]) if self.outside != "zero" else (0.0, 0.0)
        n = len(times)
        if self.interpolation == "hold":

            def read_hold(t: float) -> float:
                if t < first:
                    return v_first
                if t > last:
                    return v_last
                return values[bisect.bisect_right(times, t) - 1]

            return read_hold

        def read_linear(t: float) -> float:
            if t < first:
                return v_first
            if t > last:
                return v_last
            i = bisect.bisect_right(times, t)
            if i >= n:
                return values[-1]
            t0, t1 = times[i - 1], times[i]
            v0 = values[i - 1]
            return v0 + (values[i] - v0) * ((t - t0) / (t1 - t0))

        return read_linear

    def array(self):
        """``read(t)`` on an array of times, for the output pass (the same values as ``scalar``)."""
        times, values = np.asarray(self.time, dtype=float), np.asarray(self.values, dtype=float)
        below, above = (values[0], values[-1]) if self.outside != "zero" else (0.0, 0.0)
        hold = self.interpolation == "hold"

        def read(t):
            t = np.asarray(t, dtype=float)
            if hold:
                inside = values[np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1)]
            else:
                inside = np.interp(t, times, values)
            return np.where(t < times[0], below, np.where(t > times[-1], above, inside))

        return read


def tables_of(datasets: dict[str, Dataset], keys: Iterable[str]) -> dict[str, Table]:
    """The tables of the data keys that a system reads (``data:NAME.COLUMN``), sorted by key."""
    out = {}
    for key in sorted(keys):
        name, column = key[len(PREFIX) :].split(".", 1)
        out[key] = Table.of(name, datasets[name], column)
    return out


def breaks(tables: Iterable[Table], t_end: float) -> list[float]:
    """The instants strictly inside ``(0, t_end)`` where a column read jumps: a held column's
    samples whose value differs from the one before, and a span's ends read as ``zero`` outside.

    A linear column's samples, where only its slope changes, are not breaks: an error-controlled
    step goes over a kink at the cost of a rejected step or two, while starting afresh at each
    sample costs a multistep method its order every time. Driving the string tube with its own
    torque sampled at 1 ms, restarting at every sample made LSODA's thetaP 20 times further from
    the run with the expression (2.8e-5 rad, against 1.3e-6 rad: the interpolation's own error)
    and 3 times slower; Radau, RK45 and DOP853 were as close either way."""
    times: set[float] = set()
    for table in tables:
        t, v = table.time, table.values
        if table.interpolation == "hold":
            times.update(t[i] for i in range(1, len(t)) if v[i] != v[i - 1])
        if table.outside == "zero":
            times.update(edge for edge, value in ((t[0], v[0]), (t[-1], v[-1])) if value != 0.0)
    return sorted(b for b in times if 0.0 < b < t_end)


def check_span(tables: Iterable[Table], t_end: float) -> None:
    """Refuse a run over ``[0, t_end]`` that reads a ``refuse`` data set outside its span."""
    problems = []
    seen = set()
    for table in tables:
        if table.outside != "refuse" or table.dataset in seen:
            continue
        first, last = table.time[0], table.time[-1]
        if first > 0.0 or last < t_end:
            seen.add(table.dataset)
            problems.append(
                Diagnostic(
                    "outside-data",
                    f"data set {table.dataset} covers t = {first:g} to {last:g} s, but the run goes from 0 to "
                    f"{t_end:g} s and the data set refuses to be read outside its span",
                    field=f"datasets.{table.dataset}.outside",
                    hint=f"simulate within {first:g} to {last:g} s, or set outside to 'hold' or 'zero'",
                )
            )
    if problems:
        raise ModelError(problems)


__all__ = ["PREFIX", "Table", "breaks", "check_span", "data_key", "tables_of"]
