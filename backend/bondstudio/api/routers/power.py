"""``/api/power``: the power view of a simulation (Fig. 11 of the paper, for any model)."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import Response

from bondstudio.analyses.power import power_view
from bondstudio.api.deps import Services, ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import HEAVY_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_power import PowerRequest, PowerResponse
from bondstudio.services.running import SimulationOptions, dumps, run_heavy, run_simulation, stopped_at

router = APIRouter(
    prefix="/api",
    tags=["simulation"],
    route_class=StrictJSONRoute,
    responses=HEAVY_RESPONSES,
)


@router.post("/power", response_model=PowerResponse, summary="Power and energy transactions of a simulation")
async def power_of_model(body: PowerRequest, request: Request, services: ServicesDep) -> Response:
    """Simulate as ``POST /api/simulate`` does (same body, limits and budget) and answer the power
    view: what the sources put in, what non-conservative two-ports (an NCTF's external supply)
    draw from outside, the rate of change of each storage element's energy and each resistor's
    loss, over time and as a table of energies over the run, with the balance error.

    The solver integrates the energy through every source, resistor and NCTF alongside the
    states, so the balance closes to the solver's tolerance (``totals.relative_error``).

    With ``run`` it can be stopped as ``/api/simulate`` can: the view is then of the run up to
    ``stopped_at``, with ``partial: true``.
    """
    return await run_heavy(request.is_disconnected, services, _power, body, services, run=body.run)


def _power(body: PowerRequest, services: Services) -> Response:
    doc = read_model(body.model, services.settings)
    result = run_simulation(services, doc, SimulationOptions.of(body, energy=True))
    view = power_view(result)
    view["stats"] = result.stats
    view.update(stopped_at(result))
    return Response(dumps(view), media_type="application/json")
