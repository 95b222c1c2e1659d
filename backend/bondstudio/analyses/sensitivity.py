"""Parameter sensitivity: which parameter moves which output, and when.

For an output ``y(t)`` (any result series) and a parameter ``p`` the *normalised sensitivity* is

    S(t) = (p / y) dy/dp,

the per cent change of ``y`` for a one per cent change of ``p``: dimensionless, so a string
stiffness in N/m and a damping in N s/m can be ranked side by side. It is computed by central
differences on the compiled system: every varied parameter is moved to ``p (1 ± h)`` and the model
re-integrated (one analysis shared by all ``2 n + 1`` runs, so each run is a re-integration only),
and ``dy/dp = (y+ - y-) / (2 h p)``, exact to O(h²) and to the integrator's error over ``h``. The
runs are therefore made at tolerances tighter than the model's (:data:`RTOL`, :data:`ATOL`) unless
the caller asks for tighter still. A switch (an end stop, a diode) moves with the parameter and
is located in every run, so the difference sees the shifted switch rather than a stepped-over one.

Where ``y`` passes through zero the ratio ``p / y`` is unbounded: there ``S`` is not given
(``None``, a gap in its plot) wherever ``|y|`` is below :data:`NEGLIGIBLE` of its largest value.
The ranking uses a measure that is always defined: the root mean square over the run of
``p dy/dp / max|y|`` (how much of the output's own scale a 100 % change of the parameter moves it),
with the largest ``|S|`` and when it occurs beside it. A parameter whose value is 0 has ``S = 0``
by definition (a relative step of it is no step): it is reported in ``notes``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import Analysis, analyze
from bondstudio.solving.result import Result
from bondstudio.solving.simulate import parameter_values, simulate

#: Relative step of the central differences: the truncation error is O(h^2) = 1e-6 of the
#: curvature, the integrator's noise (about RTOL) is amplified by 1 / h to about 1e-5.
DEFAULT_STEP = 1e-3
#: The tolerances of the runs (the model's own when they are tighter).
RTOL = 1e-9
ATOL = 1e-12
#: |y| below this fraction of max |y|: the normalised sensitivity is not given there.
NEGLIGIBLE = 1e-3
#: The most outputs and varied parameters of one request (each parameter costs two runs).
MAX_OUTPUTS = 8
MAX_PARAMETERS = 24

#: ``run(parameters, rtol, atol) -> Result``: one simulation with these parameter overrides.
Runner = Callable[[dict[str, float], float, float], Result]


@dataclass(frozen=True)
class Ranked:
    """One parameter's effect on one output."""

    parameter: str
    #: RMS over the run of p dy/dp / max|y|.
    score: float
    #: Largest |S| where S is given, and its time (None where S is never given).
    peak: float | None
    peak_t: float | None

    def to_dict(self) -> dict[str, Any]:
        return {"parameter": self.parameter, "score": self.score, "peak": self.peak, "peak_t": self.peak_t}


@dataclass
class Sensitivity:
    """The normalised sensitivity of every output to every varied parameter over time."""

    t: np.ndarray
    outputs: list[str]
    parameters: list[str]
    #: The varied parameters' values (overrides applied, expressions evaluated).
    values: dict[str, float]
    #: output -> parameter -> S(t) (NaN where it is not given).
    normalised: dict[str, dict[str, np.ndarray]]
    #: output -> parameter -> dy/dp(t), in the output's unit per the parameter's.
    derivative: dict[str, dict[str, np.ndarray]]
    #: output -> the parameters, most influential first.
    ranking: dict[str, list[Ranked]]
    notes: list[Diagnostic] = field(default_factory=list)
    runs: int = 0

    def to_dict(self) -> dict[str, Any]:
        def floats(a: np.ndarray) -> list[float | None]:
            return [float(v) if math.isfinite(v) else None for v in a]

        return {
            "t": self.t.tolist(),
            "outputs": self.outputs,
            "parameters": self.parameters,
            "values": self.values,
            "normalised": {y: {p: floats(s) for p, s in row.items()} for y, row in self.normalised.items()},
            "derivative": {y: {p: floats(s) for p, s in row.items()} for y, row in self.derivative.items()},
            "ranking": {y: [r.to_dict() for r in rows] for y, rows in self.ranking.items()},
            "notes": [d.to_dict() for d in self.notes],
            "runs": self.runs,
        }


def check(doc: ModelDocument, outputs: Sequence[str], vary: Sequence[str], step: float) -> None:
    """Refuse a request that cannot be answered, naming the field (before any run)."""
    problems: list[Diagnostic] = []
    if not outputs:
        problems.append(Diagnostic("bad-sensitivity", "outputs: name one or more result series", field="outputs"))
    if len(outputs) > MAX_OUTPUTS:
        text = f"outputs: {len(outputs)} outputs are more than the {MAX_OUTPUTS} one request may have"
        problems.append(Diagnostic("bad-sensitivity", text, field="outputs"))
    if len(vary) > MAX_PARAMETERS:
        text = f"vary: {len(vary)} parameters are more than the {MAX_PARAMETERS} one request may vary"
        problems.append(Diagnostic("bad-sensitivity", text, field="vary"))
    for i, name in enumerate(vary):
        if name not in doc.parameters:
            problems.append(
                Diagnostic(
                    "unknown-parameter",
                    f"vary[{i}]: the model has no parameter {name!r}",
                    field=f"vary[{i}]",
                    hint="vary the model's own parameters (its parameters section)",
                )
            )
    if len(set(vary)) != len(vary):
        problems.append(Diagnostic("bad-sensitivity", "vary: a parameter is named twice", field="vary"))
    if not (math.isfinite(step) and 0.0 < step <= 0.1):
        text = f"step: the relative step must be in (0, 0.1], not {step!r}"
        problems.append(Diagnostic("bad-sensitivity", text, field="step"))
    if problems:
        raise ModelError(problems)


def default_parameters(doc: ModelDocument) -> list[str]:
    """The parameters varied when none are named: those given as numbers (not as expressions of
    others, which follow them), at most :data:`MAX_PARAMETERS`, in the document's order."""
    return [n for n, p in doc.parameters.items() if isinstance(p.value, int | float)][:MAX_PARAMETERS]


def sensitivity(
    doc: ModelDocument,
    outputs: Sequence[str],
    run: Runner,
    vary: Sequence[str] | None = None,
    parameters: dict[str, float] | None = None,
    step: float = DEFAULT_STEP,
    rtol: float | None = None,
    atol: float | None = None,
) -> Sensitivity:
    """The normalised sensitivities of ``outputs`` to ``vary`` (default: :func:`default_parameters`)
    about the parameters ``parameters`` (overrides of the document's), by central differences.

    ``run`` simulates one point (the API's runs keep its limits and budget; a script passes
    :func:`simulate` bound to the document). Raises ModelError naming the field at fault."""
    vary = list(vary) if vary is not None else default_parameters(doc)
    outputs = list(outputs)
    check(doc, outputs, vary, step)
    overrides = dict(parameters or {})
    values = parameter_values(doc, vary, overrides)
    rtol = min(RTOL, rtol) if rtol is not None else RTOL
    atol = min(ATOL, atol) if atol is not None else ATOL
    base = run(overrides, rtol, atol)
    missing = [(i, y) for i, y in enumerate(outputs) if y not in base.series]
    if missing:
        raise ModelError(
            [
                Diagnostic("unknown-series", f"outputs[{i}]: the result has no series {y!r}", field=f"outputs[{i}]")
                for i, y in missing
            ]
        )
    t = base.t
    y0 = {y: np.asarray(base[y], dtype=float) for y in outputs}
    notes: list[Diagnostic] = []
    if base.stats.get("partial"):
        raise ModelError([Diagnostic("stopped", "the run about the parameters was stopped before its end")])
    normalised: dict[str, dict[str, np.ndarray]] = {y: {} for y in outputs}
    derivative: dict[str, dict[str, np.ndarray]] = {y: {} for y in outputs}
    runs = 1
    for name in vary:
        p = values[name]
        if p == 0.0:
            notes.append(
                Diagnostic(
                    "zero-parameter",
                    f"{name} is 0: a relative change of it is no change, so its sensitivity is 0",
                    severity="info",
                    field=name,
                )
            )
            for y in outputs:
                normalised[y][name] = np.zeros_like(t)
                derivative[y][name] = np.full_like(t, np.nan)
            continue
        up = run({**overrides, name: p * (1 + step)}, rtol, atol)
        down = run({**overrides, name: p * (1 - step)}, rtol, atol)
        runs += 2
        for r in (up, down):
            if r.stats.get("partial") or len(r.t) != len(t):
                raise ModelError([Diagnostic("stopped", f"a run with {name} changed was stopped before its end")])
        for y in outputs:
            dy = (np.asarray(up[y], dtype=float) - np.asarray(down[y], dtype=float)) / (2 * step * p)
            derivative[y][name] = dy
            normalised[y][name] = _normalised(p, y0[y], dy)
    ranking = {y: _rank(t, y0[y], {n: values[n] * derivative[y][n] for n in vary}, normalised[y]) for y in outputs}
    return Sensitivity(t, outputs, vary, values, normalised, derivative, ranking, notes, runs)


def simulation_runner(doc: ModelDocument, analysis: Analysis | None = None, **settings: Any) -> Runner:
    """A :data:`Runner` for scripts and the command line: :func:`simulate` of ``doc`` with the
    document's settings (or ``settings``: t_end, points, method, ...), one analysis for every run."""
    shared = analysis or analyze(doc)

    def run(parameters: dict[str, float], rtol: float, atol: float) -> Result:
        return simulate(doc, parameters=parameters, rtol=rtol, atol=atol, analysis=shared, **settings)

    return run


def _normalised(p: float, y: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """(p / y) dy/dp where |y| is not negligible, NaN elsewhere."""
    scale = float(np.max(np.abs(y))) if y.size else 0.0
    given = np.abs(y) > NEGLIGIBLE * scale
    out = np.full_like(y, np.nan)
    np.divide(p * dy, y, out=out, where=given)
    return out


def _rank(t: np.ndarray, y: np.ndarray, scaled: dict[str, np.ndarray], s: dict[str, np.ndarray]) -> list[Ranked]:
    """The parameters by the RMS over time of p dy/dp / max|y| (trapezoidal in t), largest first."""
    scale = float(np.max(np.abs(y))) if y.size else 0.0
    span = float(t[-1] - t[0]) if t.size > 1 else 0.0
    rows = []
    for name, v in scaled.items():
        w = np.nan_to_num(v / scale) if scale > 0 else np.zeros_like(v)
        score = math.sqrt(float(np.trapezoid(w * w, t)) / span) if span > 0 else float(np.abs(w).max(initial=0.0))
        given = np.isfinite(s[name])
        if given.any():
            k = int(np.argmax(np.where(given, np.abs(s[name]), -1.0)))
            peak, peak_t = float(abs(s[name][k])), float(t[k])
        else:
            peak = peak_t = None
        rows.append(Ranked(name, score, peak, peak_t))
    return sorted(rows, key=lambda r: -r.score)


__all__ = [
    "DEFAULT_STEP",
    "MAX_OUTPUTS",
    "MAX_PARAMETERS",
    "Ranked",
    "Sensitivity",
    "check",
    "sensitivity",
    "simulation_runner",
]
