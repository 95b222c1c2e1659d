"""The power view of a result (Fig. 11 of the paper, for any model).

Power transactions per element and in total: what the sources deliver, what non-conservative
transformers draw from outside, the rate of change of each storage element's energy and each
resistor's loss; and a table of energies over the run with the balance error. Works on any
Result; with ``simulate(..., energy=True)`` the delivered and dissipated energies are integrated
by the solver itself (states ``ID.W``), which keeps the balance error at the solver's tolerance.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.integrate import cumulative_trapezoid

from bondstudio.solving.simulate import Result

#: How each category of element takes part in the balance, and the sign of its power in it.
ROLES = {"source": "input", "two-port": "external", "storage": "stored", "resistor": "dissipated"}


def element_power(result: Result) -> dict[str, np.ndarray]:
    """Power of each element in the sense of its role: delivered by a source, drawn from outside
    by a two-port, taken into storage, dissipated by a resistor."""
    out = {}
    for element, (category, bonds) in result.ports.items():
        if category not in ROLES:
            continue
        into = sum(
            (result.series[f"{b}.P"] if inward else -result.series[f"{b}.P"] for b, inward in bonds),
            np.zeros_like(result.t),
        )
        out[element] = -into if category in ("source", "two-port") else into
    return out


def element_work(result: Result, element: str, power: np.ndarray) -> np.ndarray:
    """Energy through an element since t = 0: the solver's own integral when it was asked for
    (``ID.W``), else the trapezoidal integral of its power over the output times."""
    if f"{element}.W" in result.series:
        return result.series[f"{element}.W"]
    return cumulative_trapezoid(power, result.t, initial=0.0)


def power_balance(result: Result, powers: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Power transactions at each output time (Fig. 11 of the paper).

    ``input``: power delivered by sources; ``external``: power supplied by non-conservative
    transformers; ``stored``: rate of change of stored energy; ``dissipated``: power taken by
    resistors; ``residual``: input + external - stored - dissipated (zero up to rounding).
    """
    powers = element_power(result) if powers is None else powers
    out = {role: np.zeros_like(result.t) for role in ("input", "external", "stored", "dissipated")}
    for element, p in powers.items():
        role = ROLES[result.ports[element][0]]
        out[role] = out[role] + p
    out["residual"] = out["input"] + out["external"] - out["stored"] - out["dissipated"]
    return out


def energy_balance(result: Result) -> dict[str, np.ndarray]:
    """Energies since t = 0: supplied (sources and external), stored (change), dissipated.

    Exact to the solver's tolerance for a result of ``simulate(..., energy=True)``; otherwise
    the supplied and dissipated energies are trapezoidal integrals over the output times.
    """
    zero = np.zeros_like(result.t)
    supplied, stored, dissipated = zero.copy(), zero.copy(), zero.copy()
    for element, p in element_power(result).items():
        category = result.ports[element][0]
        if category == "storage":
            energy = result.series[f"{element}.E"]
            stored = stored + (energy - energy[0])
        elif category == "resistor":
            dissipated = dissipated + element_work(result, element, p)
        else:
            supplied = supplied + element_work(result, element, p)
    return {"supplied": supplied, "stored": stored, "dissipated": dissipated, "error": supplied - stored - dissipated}


def power_view(result: Result) -> dict[str, Any]:
    """Power and energy transactions of a result, as JSON-ready data."""
    powers = element_power(result)
    rows = []
    totals = {"input": 0.0, "external": 0.0, "stored": 0.0, "dissipated": 0.0}
    series = power_balance(result, powers)
    for element, p in powers.items():
        category = result.ports[element][0]
        role = ROLES[category]
        if category == "storage":
            energy = result.series[f"{element}.E"]
            change = float(energy[-1] - energy[0])
            row = {
                "element": element,
                "role": role,
                "energy_start": float(energy[0]),
                "energy_end": float(energy[-1]),
                "energy": change,
            }
        else:
            change = float(element_work(result, element, p)[-1])
            row = {"element": element, "role": role, "energy": change}
        row["peak_power"] = float(np.max(np.abs(p))) if len(p) else 0.0
        totals[role] += change
        rows.append(row)
    supplied = totals["input"] + totals["external"]
    error = supplied - totals["stored"] - totals["dissipated"]
    scale = max(abs(totals["input"]), abs(supplied), 1e-300)
    return {
        "t": result.t.tolist(),
        "series": {k: v.tolist() for k, v in series.items()},
        "elements": {k: v.tolist() for k, v in powers.items()},
        "table": rows,
        "totals": {**totals, "supplied": supplied, "balance_error": error, "relative_error": abs(error) / scale},
    }
