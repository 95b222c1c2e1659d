"""Request and response models of ``POST /api/sensitivity`` (part of the wire schema).

Kept apart like the power view's and the linearisation's; the engine side is
:mod:`bondstudio.analyses.sensitivity`.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.analyses.sensitivity import DEFAULT_STEP, MAX_OUTPUTS, MAX_PARAMETERS
from bondstudio.api.schemas import EXAMPLE_MODEL, RunRequest
from bondstudio.api.schemas_linearize import NoteOut

SeriesName = Annotated[str, Field(min_length=1, max_length=200)]
ParameterName = Annotated[str, Field(min_length=1, max_length=64)]


class SensitivityRequest(RunRequest):
    """The outputs whose sensitivity is wanted, the parameters varied and the relative step; the
    rest as ``/api/simulate`` (model, parameter overrides about which it is taken, settings)."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [{"model": EXAMPLE_MODEL, "outputs": ["K.q"], "vary": ["k", "b"], "t_end": 2.0, "points": 201}]
        },
    )

    outputs: list[SeriesName] = Field(
        min_length=1,
        max_length=MAX_OUTPUTS,
        description='Result series whose sensitivity is wanted: states, outputs, BOND.e, BOND.f, e.g. ["thetaP"].',
    )
    vary: list[ParameterName] | None = Field(
        default=None,
        max_length=MAX_PARAMETERS,
        description="Parameters to vary (each costs two runs); default: those of the model given as numbers "
        f"(at most {MAX_PARAMETERS}).",
    )
    step: float = Field(
        default=DEFAULT_STEP,
        gt=0,
        le=0.1,
        description="Relative step of the central differences: each parameter is moved to p (1 ± step).",
    )


class RankedOut(BaseModel):
    parameter: str
    score: float = Field(
        description="RMS over the run of p dy/dp / max|y|: the share of the output's scale a 100 % change moves."
    )
    peak: float | None = Field(description="Largest |(p / y) dy/dp| where it is given.")
    peak_t: float | None = Field(description="When the peak occurs, in s.")


class SensitivityResponse(BaseModel):
    """Normalised sensitivities (p / y) dy/dp over time, derivatives dy/dp, and a ranking per output."""

    t: list[float]
    outputs: list[str]
    parameters: list[str]
    values: dict[str, float] = Field(description="The varied parameters' values the sensitivities are taken at.")
    normalised: dict[str, dict[str, list[float | None]]] = Field(
        description="output -> parameter -> (p / y) dy/dp at each time; null where |y| is below 1e-3 of its peak."
    )
    derivative: dict[str, dict[str, list[float | None]]] = Field(
        description="output -> parameter -> dy/dp at each time."
    )
    ranking: dict[str, list[RankedOut]] = Field(description="output -> the parameters, most influential first.")
    notes: list[NoteOut]
    runs: int = Field(description="Simulations made: 1 + 2 per varied non-zero parameter.")
