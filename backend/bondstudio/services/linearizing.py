"""Linearising for the API (``POST /api/linearize`` and the live channel), within the limits.

The model is analysed within the analysis budget; the run to the operating point's time goes
through :func:`~bondstudio.services.running.run_simulation` (its limits, time budget and slots,
its errors then named ``at.t`` rather than ``t_end``); the linearisation itself checks the work's
deadline. Engine diagnostics about the request (``inputs[0]``, ``outputs[2]``, ``at``,
``frequencies.count``, an unknown parameter) keep their field; those about the document get the
``model.`` prefix.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from bondstudio.analyses.linearize import FrequencyGrid, OperatingPoint, linearize
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model import ModelDocument
from bondstudio.services.container import Services
from bondstudio.services.problems import ApiError, Problem, problems_from_diagnostics
from bondstudio.services.running import SimulationOptions, analysis_budget, analysis_of, run_simulation
from bondstudio.services.stopping import stopped_problem
from bondstudio.solving.result import Result

#: Fields of a linearisation request that an engine diagnostic may name as they are.
_REQUEST_FIELDS = ("inputs", "outputs", "at", "frequencies")


def _place(diagnostics: Sequence[Diagnostic], overrides: dict[str, float]) -> list[Problem]:
    out: list[Problem] = []
    for d in diagnostics:
        field = d.field or ""
        request_level = (
            field.split("[", 1)[0].split(".", 1)[0] in _REQUEST_FIELDS
            or d.code == "unknown-parameter"
            or (field.startswith("parameters.") and field.split(".", 1)[1] in overrides)
        )
        out += problems_from_diagnostics([d], "" if request_level else "model")
    return out


def _at_t(problems: list[Problem]) -> list[Problem]:
    """Problems of the run to the operating point: its ``t_end`` is the request's ``at.t``."""
    return [
        p.model_copy(update={"field": "at.t", "message": f"at.t: the run to the operating point: {p.message}"})
        if p.field in ("t_end", "points")
        else p
        for p in problems
    ]


def linearize_within_limits(
    services: Services,
    doc: ModelDocument,
    parameters: dict[str, float],
    inputs: Sequence[str],
    outputs: Sequence[str],
    at: OperatingPoint,
    frequencies: FrequencyGrid,
) -> dict[str, Any]:
    """The linearisation as JSON data; any failure is an ApiError (422) naming what is at fault."""
    analysis = analysis_of(doc, seconds=services.settings.analysis_budget)
    if not analysis.ok:
        raise ApiError(422, problems_from_diagnostics(analysis.errors, "model"))

    def run(t: float) -> Result:
        try:
            result = run_simulation(services, doc, SimulationOptions.model_construct(parameters=parameters, t_end=t))
        except ApiError as exc:
            raise ApiError(exc.status, _at_t(exc.problems), exc.headers) from None
        if result.stats.get("partial"):  # stopped short of at.t: that is not the operating point
            raise ApiError(422, [stopped_problem("the run to the operating point")])
        return result

    try:
        with analysis_budget(services.settings.analysis_budget):
            lin = linearize(doc, parameters, inputs, outputs, at, frequencies, run=run)
            return lin.to_dict()
    except ModelError as exc:
        raise ApiError(422, _place(exc.diagnostics, parameters)) from None
