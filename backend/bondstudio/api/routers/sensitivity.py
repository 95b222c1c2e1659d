"""``/api/sensitivity``: which parameter moves which output, and when (normalised sensitivities)."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import Response

from bondstudio.api.deps import Services, ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import HEAVY_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_sensitivity import SensitivityRequest, SensitivityResponse
from bondstudio.services.running import SimulationOptions, dumps, run_heavy
from bondstudio.services.sensitivities import sensitivity_within_limits

router = APIRouter(
    prefix="/api",
    tags=["simulation"],
    route_class=StrictJSONRoute,
    responses=HEAVY_RESPONSES,
)


@router.post("/sensitivity", response_model=SensitivityResponse, summary="Parameter sensitivities of outputs")
async def sensitivity_of_model(body: SensitivityRequest, request: Request, services: ServicesDep) -> Response:
    """The normalised sensitivity ``(p / y) dy/dp`` of each output to each varied parameter over
    time, by central differences (each parameter moved to ``p (1 ± step)``, the model re-integrated
    at tolerances tighter than its own), with ``dy/dp`` and, per output, the parameters ranked by
    how much of the output's scale they move. Each run is simulated as ``/api/simulate`` would
    (same limits, budget and slots); 422 naming ``outputs[i]``, ``vary[i]`` or ``step``. With
    ``run`` it can be stopped (``POST /api/runs/{run}/stop``): sensitivities have no partial
    answer, so a stopped one answers 422 ``stopped``."""
    return await run_heavy(request.is_disconnected, services, _sensitivity, body, services, run=body.run)


def _sensitivity(body: SensitivityRequest, services: Services) -> Response:
    doc = read_model(body.model, services.settings)
    options = SimulationOptions.of(body)
    data = sensitivity_within_limits(services, doc, list(body.outputs), body.vary, body.step, options)
    return Response(dumps(data), media_type="application/json")
