"""The simulation settings, defined once: the document's defaults and a run's overrides.

Each setting (t_end, points, method, rtol, atol, max_step) is one annotated type here, with its
bounds and description. :class:`Simulation` is the document's (every setting given, with the
defaults of a new model); :class:`SimulationSettings` is a run's, each setting ``None`` for "the
model's own": the API's requests, the live channel, a study's runs and the runner
(``bondstudio.services.running.SimulationOptions``) take it, and ``simulate`` resolves its
keywords against the document's with :meth:`Simulation.overridden_by`.

The integrators themselves (their ``solve`` and capabilities) are the registry of
:mod:`bondstudio.solving.integrators`, a stage above the document; it is checked at import
against :data:`INTEGRATOR_NAMES`, so that the document, the API's schema (an enum) and the
registry list the same ones.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidatorFunctionWrapHandler, WrapValidator
from pydantic_core import PydanticCustomError

#: The registered integrators, in the registry's order (the first is the default).
IntegratorName = Literal["LSODA", "Radau", "BDF", "RK45", "DOP853", "Euler", "RK4", "SymplecticEuler"]
INTEGRATOR_NAMES: tuple[str, ...] = get_args(IntegratorName)

#: The error type (and problem code) of an unknown integrator, as ``simulate`` reports it.
BAD_SETTING = "bad-setting"


def _known_integrator(value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
    if isinstance(value, str):  # "rk45" or "lsoda " name a registered integrator too
        value = next((n for n in INTEGRATOR_NAMES if n.lower() == value.strip().lower()), value)
    try:
        return handler(value)
    except ValidationError:
        raise PydanticCustomError(
            BAD_SETTING,
            "unknown integrator {method}; use one of {names}",
            {"method": repr(value), "names": ", ".join(INTEGRATOR_NAMES)},
        ) from None


EndTime = Annotated[float, Field(gt=0, allow_inf_nan=False, description="End time in seconds.")]
Points = Annotated[int, Field(ge=2, description="Output points, evenly spaced from 0 to t_end.")]
Method = Annotated[
    IntegratorName,
    WrapValidator(_known_integrator),
    Field(description=f"Integrator, one of {', '.join(INTEGRATOR_NAMES)} (LSODA detects stiffness)."),
]
RelativeTolerance = Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False, description="Relative tolerance.")]
AbsoluteTolerance = Annotated[float, Field(gt=0, allow_inf_nan=False, description="Absolute tolerance.")]
MaxStep = Annotated[
    float, Field(gt=0, description="Largest step of the integrator in seconds (default: the output interval).")
]

SETTINGS = ("t_end", "points", "method", "rtol", "atol", "max_step")


class SimulationSettings(BaseModel):
    """Time span and solver options of a run, each ``None`` for the model's own (simulation
    requests, the live channel's messages and a study's runs all take these)."""

    model_config = ConfigDict(extra="forbid")

    t_end: EndTime | None = None
    points: Points | None = None
    method: Method | None = None
    rtol: RelativeTolerance | None = None
    atol: AbsoluteTolerance | None = None
    max_step: MaxStep | None = None

    def given(self) -> dict[str, Any]:
        """The settings this run sets (those not ``None``), by name."""
        return {k: v for k in SETTINGS if (v := getattr(self, k)) is not None}


class Simulation(BaseModel):
    """Default simulation settings of the model (each can be overridden per run)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    t_end: EndTime = 1.0
    points: Points = 501
    method: Method = "LSODA"
    rtol: RelativeTolerance = 1e-8
    atol: AbsoluteTolerance = 1e-10
    max_step: MaxStep | None = None

    def overridden_by(self, **given: Any) -> Simulation:
        """These settings with those a run gives in their place (``SimulationSettings.given()``),
        not validated again: they may come from a script, and ``simulate`` checks them, naming
        the setting. (A copy, not a new model: 13 us a run that overrides a setting, 1 us one that
        overrides none, against 30 us to construct one; best of 5 on the shared 2-core machine.)"""
        return self.model_copy(update=given) if given else self
