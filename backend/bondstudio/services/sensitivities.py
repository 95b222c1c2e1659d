"""Sensitivities for the API (``POST /api/sensitivity``), within the limits.

Every run goes through :func:`~bondstudio.services.running.run_simulation` (its limits, time budget
and slots); the request is checked before the first run, so a bad field answers at once. The
whole request has the simulation time budget too (``BONDSTUDIO_TIME_BUDGET``): no run starts past
it, so ``2 n + 1`` runs cannot hold a worker for ``2 n + 1`` budgets. Engine
diagnostics about the request (``outputs[1]``, ``vary[0]``, ``step``) keep their field; those about
the document get the ``model.`` prefix.
"""

from __future__ import annotations

from time import perf_counter
from typing import Any

from bondstudio.analyses.sensitivity import sensitivity
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument
from bondstudio.services.container import Services
from bondstudio.services.problems import ApiError, problems_from_diagnostics
from bondstudio.services.running import SimulationOptions, run_simulation
from bondstudio.services.stopping import stopped_problem
from bondstudio.solving.result import Result

#: Fields of a sensitivity request that an engine diagnostic may name as they are.
_REQUEST_FIELDS = ("outputs", "vary", "step", "parameters")


def sensitivity_within_limits(
    services: Services,
    doc: ModelDocument,
    outputs: list[str],
    vary: list[str] | None,
    step: float,
    options: SimulationOptions,
) -> dict[str, Any]:
    """The sensitivities as JSON data; any failure is an ApiError (422) naming what is at fault."""
    budget = services.settings.time_budget
    start = perf_counter()
    done = 0

    def run(parameters: dict[str, float], rtol: float, atol: float) -> Result:
        nonlocal done
        if done and perf_counter() - start > budget:
            raise ApiError.one(
                422,
                "time-budget",
                f"the sensitivity's runs used the time budget of {budget:g} s after {done} runs",
                field="vary",
                hint="vary fewer parameters, ask for fewer points or a shorter t_end, or raise BONDSTUDIO_TIME_BUDGET",
            )
        done += 1
        opts = options.model_copy(update={"parameters": parameters, "rtol": rtol, "atol": atol, "series": None})
        result = run_simulation(services, doc, opts)
        if result.stats.get("partial"):
            raise ApiError(422, [stopped_problem("the sensitivity's runs")])
        return result

    try:
        found = sensitivity(
            doc, outputs, run, vary=vary, parameters=options.parameters, step=step, rtol=options.rtol, atol=options.atol
        )
    except ModelError as exc:
        problems = []
        for d in exc.diagnostics:
            request_level = (d.field or "").split("[", 1)[0].split(".", 1)[0] in _REQUEST_FIELDS
            problems += problems_from_diagnostics([d], "" if request_level else "model")
        raise ApiError(422, problems) from None
    return found.to_dict()
