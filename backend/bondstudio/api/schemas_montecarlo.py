"""Request and response models of Monte Carlo studies (``/api/montecarlo``; part of the wire schema).

A Monte Carlo study is a study (same pool, limits and budget, same status and progress stream as
``/api/studies``) whose runs are drawn rather than laid on a grid; the engine side is
:mod:`bondstudio.analyses.montecarlo`.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.analyses.montecarlo import MAX_OUTPUTS, MAX_SAMPLES, Kind
from bondstudio.api.errors import Problem
from bondstudio.api.schemas import EXAMPLE_MODEL, ModelIn, Number, _Request
from bondstudio.api.schemas_power import StudySettingsIn, StudyStatusName

SeriesName = Annotated[str, Field(min_length=1, max_length=200)]


class DistributionIn(_Request):
    """How one parameter is drawn: normal (``std``, ``mean`` defaulting to the parameter's value,
    truncated to ``min``/``max`` when given), uniform or loguniform (``min`` and ``max``)."""

    parameter: str = Field(min_length=1, max_length=64, description="A parameter of the model.")
    kind: Kind
    mean: Number | None = None
    std: Number | None = Field(default=None, description="Standard deviation of a normal distribution.")
    min: Number | None = None
    max: Number | None = None


class MonteCarloRequest(_Request):
    """The model run at parameters drawn from distributions; the band of its outputs."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "model": EXAMPLE_MODEL,
                    "distributions": [
                        {"parameter": "k", "kind": "normal", "std": 40.0},
                        {"parameter": "b", "kind": "uniform", "min": 1.0, "max": 3.0},
                    ],
                    "outputs": ["K.q"],
                    "samples": 100,
                    "settings": {"t_end": 1.0, "points": 101},
                }
            ]
        },
    )

    model: ModelIn
    distributions: list[DistributionIn] = Field(min_length=1, max_length=64)
    outputs: list[SeriesName] = Field(min_length=1, max_length=MAX_OUTPUTS, description="Result series summarised.")
    samples: int = Field(default=100, ge=1, le=MAX_SAMPLES, description="Runs drawn.")
    seed: int = Field(default=0, ge=0, le=2**63 - 1, description="Seed of the draws: the same seed, the same band.")
    settings: StudySettingsIn = Field(default_factory=StudySettingsIn)
    parameters: dict[str, Number] = Field(
        default_factory=dict, description="Other parameters to override in every run, by name."
    )


class MonteCarloResultOut(BaseModel):
    """The band of the runs over time, per output (runs that failed are left out and listed)."""

    t: list[float]
    mean: dict[str, list[float | None]]
    std: dict[str, list[float | None]]
    quantiles: dict[str, dict[str, list[float | None]]] = Field(
        description="output -> p5, p50, p95 -> the value at each time (numpy's linear percentile)."
    )
    curves: dict[str, list[list[float | None]]] = Field(description="output -> the first 20 runs, as they are.")
    samples: list[dict[str, float]] = Field(description="The drawn parameter sets, in order.")
    failures: list[dict[str, Any]]
    runs: int = Field(description="Runs in the band.")


class MonteCarloStatus(BaseModel):
    """A Monte Carlo study and how far it has come; ``result`` once it is done."""

    id: str
    status: StudyStatusName
    done: int
    total: int
    created_at: str
    started_at: str | None = None
    finished_at: str | None = None
    seconds: float | None = None
    progress: str = Field(description="WebSocket address of the progress stream.")
    result: MonteCarloResultOut | None = None
    detail: list[Problem] | None = None
