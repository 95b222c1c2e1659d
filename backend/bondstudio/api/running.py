"""Running analyses and simulations for the API (HTTP and the live channel alike).

This is where limits are applied (points, time span, wall-clock budget, simulations at once)
and where engine diagnostics are placed in the request: a diagnostic about the document gets the
``model.`` prefix (``model.elements[2].parameters.inertance``), one about the request's own
fields does not (``parameters.Ks1``, ``t_end``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson

from bondstudio.api.deps import Services
from bondstudio.api.errors import ApiError, Problem, problems_from_diagnostics
from bondstudio.diagnostics import Diagnostic, ModelError
from bondstudio.engine import Analysis, analyze
from bondstudio.expressions import ExpressionError
from bondstudio.model import ModelDocument
from bondstudio.simulation import Result, SimulationTimeout, simulate

#: Codes of diagnostics that leave a graph well-formed: analysis answers 200 with ``ok: false``
#: for these (the editor shows the strokes it could place); any other error is a malformed
#: model (unknown element type, broken bond, bad expression, unknown name) and answers 422.
CAUSAL_CODES = frozenset({
    "causal-conflict", "derivative-causality", "algebraic-loop", "nonlinear-algebraic-loop",
    "nonlinear-derivative-storage", "law-not-invertible", "not-analysable",
})

_REQUEST_FIELDS = ("t_end", "points", "method", "rtol", "atol", "max_step")


def analysis_of(doc: ModelDocument, energy: bool = False) -> Analysis:
    """The (cached) analysis; 422 when the graph is malformed rather than causally at fault."""
    analysis = analyze(doc, energy=energy)
    malformed = [d for d in analysis.errors if d.code not in CAUSAL_CODES] if analysis.graph else analysis.errors
    if malformed or (analysis.graph is None and not analysis.errors):
        raise ApiError(422, problems_from_diagnostics(malformed or analysis.diagnostics, "model"))
    return analysis


@dataclass
class SimulationOptions:
    parameters: dict[str, float]
    t_end: float | None = None
    points: int | None = None
    method: str | None = None
    rtol: float | None = None
    atol: float | None = None
    max_step: float | None = None
    series: list[str] | None = None
    #: Also integrate the energy through sources, resistors and NCTFs (the power view).
    energy: bool = False

    @classmethod
    def of(cls, request: Any, **changes: Any) -> "SimulationOptions":
        fields = {k: getattr(request, k) for k in cls.__dataclass_fields__ if hasattr(request, k)}
        return cls(**{**fields, **changes})


def _place(diagnostics: list[Diagnostic], overrides: dict[str, float]) -> list[Problem]:
    """Problems from a failed simulate(): request fields as they are, document fields prefixed."""
    out = []
    for d in diagnostics:
        field = d.field
        if field is None:  # about the model as a whole (time budget, integrator failure)
            out += problems_from_diagnostics([d], "model")
            continue
        request_level = field in _REQUEST_FIELDS or d.code == "unknown-parameter" or (
            field.startswith("parameters.") and field.split(".", 1)[1] in overrides
        )
        out += problems_from_diagnostics([d], "" if request_level else "model")
    return out


def _check_limits(doc: ModelDocument, opts: SimulationOptions, services: Services) -> None:
    s = services.settings
    problems = []
    t_end = opts.t_end if opts.t_end is not None else doc.simulation.t_end
    points = opts.points if opts.points is not None else doc.simulation.points
    where_t = "t_end" if opts.t_end is not None else "model.simulation.t_end"
    where_n = "points" if opts.points is not None else "model.simulation.points"
    if t_end > s.max_t_end:
        problems.append(Problem(code="out-of-range", field=where_t,
                                message=f"t_end {t_end:g} s is longer than the limit of {s.max_t_end:g} s",
                                hint="simulate a shorter span, or raise BONDSTUDIO_MAX_T_END"))
    if points > s.max_points:
        problems.append(Problem(code="out-of-range", field=where_n,
                                message=f"{points} points are more than the limit of {s.max_points}",
                                hint="ask for fewer points, or raise BONDSTUDIO_MAX_POINTS"))
    if problems:
        raise ApiError(422, problems)


def run_simulation(services: Services, doc: ModelDocument, opts: SimulationOptions) -> Result:
    """Simulate within the limits; any failure is an ApiError naming what is at fault.

    Blocks (call it from a worker thread): waits for a free simulation slot for at most the
    time budget, then answers 503 so that a burst of requests cannot pile up without end.
    """
    _check_limits(doc, opts, services)
    analysis = analysis_of(doc, energy=opts.energy)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))
    budget = services.settings.time_budget
    if not services.simulation_slots.acquire(timeout=budget):
        raise ApiError(503, [Problem(code="busy", message="the server is busy with other simulations",
                                     hint="try again in a moment")], headers={"Retry-After": "1"})
    try:
        return simulate(
            doc, parameters=opts.parameters, t_end=opts.t_end, points=opts.points, method=opts.method,
            rtol=opts.rtol, atol=opts.atol, max_step=opts.max_step, time_budget=budget, analysis=analysis,
            energy=opts.energy,
        )
    except SimulationTimeout as exc:
        raise ApiError(422, _place(exc.diagnostics, opts.parameters)) from None
    except ModelError as exc:
        raise ApiError(422, _place(exc.diagnostics, opts.parameters)) from None
    except ExpressionError as exc:
        # Normally reported by the engine as a diagnostic; this names the parameter if it escapes.
        raise ApiError(422, [_expression_problem(doc, exc)]) from None
    finally:
        services.simulation_slots.release()


def _expression_problem(doc: ModelDocument, exc: ExpressionError) -> Problem:
    names = [n for n, p in doc.parameters.items() if isinstance(p.value, str) and p.value == exc.text]
    field = f"model.parameters.{names[0]}.value" if names else "model"
    who = f"parameter {names[0]}: " if names else ""
    return Problem(code="bad-expression", field=field, message=f"{who}{exc}",
                   hint="expressions use numbers, parameters, t and the listed functions")


def result_data(result: Result, names: list[str] | None) -> dict[str, Any]:
    """The result as JSON data (only the series ``names`` when given; 422 for an unknown one)."""
    if names is not None:
        unknown = [(i, n) for i, n in enumerate(names) if n not in result.series]
        if unknown:
            known = ", ".join(list(result.series)[:40])
            raise ApiError(422, [Problem(code="unknown-series", field=f"series[{i}]",
                                         message=f"the result has no series {n!r}", hint=f"series: {known}")
                                 for i, n in unknown[:20]])
    chosen = result.series if names is None else {n: result.series[n] for n in names}
    # Result.to_dict's shape, with the arrays left to orjson (to_dict's lists cost 2 ms more).
    data = result.to_dict([])
    data["t"] = np.ascontiguousarray(result.t, dtype=float)
    data["series"] = {k: np.ascontiguousarray(v, dtype=float) for k, v in chosen.items()}
    data["columns"] = [c for c in result.columns if names is None or c in chosen]
    return data


def dumps(data: Any) -> bytes:
    """Fast JSON (numpy arrays welcome; NaN and infinities become null)."""
    return orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)
