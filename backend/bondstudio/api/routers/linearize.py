"""``/api/linearize``: a model about an operating point -> A, B, C, D, modes, transfer functions, Bode."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import Response

from bondstudio.api.deps import Services, ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import HEAVY_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_linearize import LinearizeRequest, LinearizeResponse
from bondstudio.services.linearizing import linearize_within_limits
from bondstudio.services.running import dumps, run_heavy

router = APIRouter(
    prefix="/api",
    tags=["simulation"],
    route_class=StrictJSONRoute,
    responses=HEAVY_RESPONSES,
)


@router.post("/linearize", response_model=LinearizeResponse, summary="Linearise a model: modes and Bode")
async def linearize_model(body: LinearizeRequest, request: Request, services: ServicesDep) -> Response:
    """Linearise the model about an operating point: the state at ``at.t`` of a run (simulated
    as ``/api/simulate`` would, same limits and budget) or the equilibrium with the sources held
    at their value at ``at.t``. ``inputs`` are sources (their effort or flow), ``outputs`` any
    result series. Answers A, B, C, D with the state names, eigenvalues, modes (natural frequency,
    damping ratio, shape, participation), per input/output pair the frequency response
    (magnitude absolute, phase in degrees, unwrapped), poles, zeros and gain, the time scales,
    and notes (a piecewise law's branch, a kink at the point). 422 naming the input, output or
    why there is no operating point. Runs on the heavy-work pool (503 when its queue is full).
    With ``run`` it can be stopped (``POST /api/runs/{run}/stop``): a linearisation has no partial
    answer, so a stopped one answers 422 ``stopped``."""
    return await run_heavy(request.is_disconnected, services, _linearize, body, services, run=body.run)


def _linearize(body: LinearizeRequest, services: Services) -> Response:
    doc = read_model(body.model, services.settings)
    data = linearize_within_limits(services, doc, **body.arguments(body.parameters))
    return Response(dumps(data), media_type="application/json")
