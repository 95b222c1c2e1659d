"""A simulation's result: time series by name, built from an analysis and the integrator's states.

The result holds every state and observer, every bond's effort, flow and power, each storage
element's energy and the model's named outputs.
"""

from __future__ import annotations

import csv
import io
import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import IntegrationWarning, cumulative_trapezoid, quad

from bondstudio.core import expressions as ex
from bondstudio.pipeline.analysis import Analysis
from bondstudio.pipeline.equations import EquationSystem


@dataclass
class Result:
    """Time series of one simulation, by name."""

    t: np.ndarray
    series: dict[str, np.ndarray]
    #: Column order of the CSV: states, observers, outputs, then each bond's e and f.
    columns: list[str]
    stats: dict[str, Any]
    #: For the power balance: element id -> (category, [(bond, inward)]).
    ports: dict[str, tuple[str, list[tuple[str, bool]]]] = field(repr=False, default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.series[name]
        except KeyError:
            raise KeyError(f"no series {name!r}; there are: {', '.join(self.series)}") from None

    @property
    def names(self) -> list[str]:
        return list(self.series)

    def to_dict(self, names: list[str] | None = None) -> dict[str, Any]:
        chosen = self.series if names is None else {n: self[n] for n in names}
        return {
            "t": self.t.tolist(),
            "series": {k: _json_floats(v) for k, v in chosen.items()},
            "stats": self.stats,
        }

    def to_csv(self, units: Mapping[str, str] | None = None) -> str:
        """``t`` then the columns, one row per output time; with ``units`` (series -> unit, see
        ``bondstudio.pipeline.units.series_units``) each header with its unit: ``thetaA [rad]``."""
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        names = ["t", *self.columns]
        writer.writerow([f"{n} [{units[n]}]" if units and n in units else n for n in names])
        cols = [self.t] + [self.series[c] for c in self.columns]
        for row in np.column_stack(cols):
            writer.writerow([repr(float(v)) for v in row])
        return buf.getvalue()


def _json_floats(a: np.ndarray) -> list[float | None]:
    if np.all(np.isfinite(a)):
        return a.tolist()
    return [float(v) if math.isfinite(v) else None for v in a.tolist()]


def _initial_energy(system: EquationSystem, element: str, get: Callable[[str], np.ndarray]) -> float:
    """A nonlinear storage element's energy at t = 0: its law integrated over its state from 0
    (``E(q0) = integral of e(q) dq`` for a C, of ``f(p) dp`` for an I), so that ``ID.E`` is
    absolute, like a linear element's. 0 when the law involves more than its state and the
    parameters (time, other elements) or cannot be integrated from 0 (a singular law)."""
    law = system.energy_laws.get(element)
    if law is None:
        return 0.0
    x = "x:" + element
    x0 = float(get(x)[0])
    if x0 == 0.0:
        return 0.0

    def integrand(s: float) -> float:
        return ex.evaluate(law, lambda key: s if key == x else float(get(key)[0]))

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", IntegrationWarning)
            value, _ = quad(integrand, 0.0, x0, limit=200, epsabs=0.0, epsrel=1e-12)
    except (IntegrationWarning, ArithmeticError, ValueError):
        return 0.0
    return float(value) if math.isfinite(value) else 0.0


def build_result(
    analysis: Analysis, t: np.ndarray, y: np.ndarray, values: dict[str, np.ndarray], stats: dict
) -> Result:
    """The result of a run: the states ``y`` at the times ``t``, the compiled outputs ``values``
    (by key), every bond's e, f and P and each storage element's energy; ``stats`` as given."""
    graph, system, _ = analysis.simulable()

    def get(key: str) -> np.ndarray:
        key = system.key_of(key)
        if key in values:
            return values[key]
        if key == "t":
            return t
        for i, st in enumerate(system.states):
            if st.key == key:
                return y[i]
        raise KeyError(key)

    series: dict[str, np.ndarray] = {}
    columns: list[str] = []
    for i, st in enumerate(system.states):
        series[st.name] = y[i]
        columns.append(st.name)
    for name, key in system.outputs.items():
        series[name] = get(key)
        columns.append(name)
    for bond in graph.bonds:
        e, f = get("e:" + bond), get("f:" + bond)
        series[f"{bond}.e"] = e
        series[f"{bond}.f"] = f
        series[f"{bond}.P"] = e * f
        columns += [f"{bond}.e", f"{bond}.f"]
    ports: dict[str, tuple[str, list[tuple[str, bool]]]] = {}
    for el in graph.elements.values():
        if el.spec.is_junction:
            continue
        ports[el.id] = (el.spec.category, [(a.bond, a.inward) for a in el.attachments])
        if el.spec.category == "storage":
            if system.causal.storage.get(el.id) == "derivative" and el.spec.state:
                # its state has no integral of its own: the one it is solved at (ID.q, ID.p)
                series[f"{el.id}.{el.spec.state}"] = get("x:" + el.id)
            key = system.energies.get(el.id)
            if key is not None:
                series[f"{el.id}.E"] = get(key)
                continue
            # a nonlinear law: the energy at the start, then what its bond brought in since
            start = _initial_energy(system, el.id, get)
            if f"{el.id}.W" in series:  # integrated by the solver (energy=True)
                series[f"{el.id}.E"] = start + series[f"{el.id}.W"]
            else:
                a = el.bond
                power_in = series[f"{a.bond}.P"] * (1.0 if a.inward else -1.0)
                series[f"{el.id}.E"] = start + cumulative_trapezoid(power_in, t, initial=0.0)
    return Result(t, series, columns, stats, ports)
