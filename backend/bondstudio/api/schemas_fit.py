"""Request and response models of parameter fits (``/api/fits``; part of the wire schema).

Kept apart from the studies' models (:mod:`bondstudio.api.schemas_power`): a fit is checked the
same way (every bad field a 422 naming it), but what it takes and answers differ.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from bondstudio.analyses.fitting import MAX_DATA_POINTS, MAX_EVALUATIONS
from bondstudio.api.errors import Problem
from bondstudio.api.schemas import EXAMPLE_MODEL, ModelIn, Number, RunId, _Request
from bondstudio.model.settings import AbsoluteTolerance, MaxStep, Method, RelativeTolerance

FitStatusName = Literal["queued", "running", "done", "failed", "cancelled"]


class FitParameterIn(_Request):
    """A parameter to fit, its bounds and start."""

    parameter: str = Field(min_length=1, max_length=200, description="A parameter of the model, e.g. 'Ks1'.")
    min: Number = Field(description="Lower bound.")
    max: Number = Field(description="Upper bound (above min).")
    start: Number | None = Field(
        default=None, description="Start value within the bounds (default: the model's value, else the middle)."
    )
    log: bool | None = Field(
        default=None,
        description="Search in log scale (min > 0). Default: when min > 0 and max / min >= 100, "
        "as for a stiffness between 1e3 and 1e6.",
    )


class FitMatchIn(_Request):
    """A measured column the model must match, against one of its result series."""

    series: str = Field(min_length=1, max_length=200, description="A result series: 'thetaP', 'K.q', 'b3.e'.")
    column: str = Field(min_length=1, max_length=200, description="A column of data.series (or of the data set).")
    weight: Number = Field(
        default=1.0, description="Weight of its residuals (say 1 / the column's noise, to mix units)."
    )


class FitDataIn(_Request):
    """The measured data: inline (``t`` and ``series``), or a data set the model carries."""

    t: list[Number] | None = Field(
        default=None,
        max_length=MAX_DATA_POINTS,
        description=f"Measured times in s, increasing, from 0 on (at most {MAX_DATA_POINTS}).",
    )
    series: dict[str, list[Number]] | None = Field(
        default=None, max_length=100, description="The measured columns by name, each one value per time."
    )
    dataset: str | None = Field(
        default=None, min_length=1, max_length=200, description="Or: a data set of the model (its datasets)."
    )

    @model_validator(mode="after")
    def _inline_or_dataset(self) -> FitDataIn:
        inline = self.t is not None or self.series is not None
        if inline and self.dataset is not None:
            raise PydanticCustomError("data", "give either t and series or dataset, not both")
        if not inline and self.dataset is None:
            raise PydanticCustomError("data", "give t and series, or the name of a data set")
        if inline and (self.t is None or self.series is None):
            raise PydanticCustomError("data", "inline data need both t and series")
        return self


class FitWindowIn(_Request):
    """The time window whose measured values count (default: all of them)."""

    t0: Number | None = Field(default=None, description="From this time in s (default: the first).")
    t1: Number | None = Field(default=None, description="To this time in s (default: the last).")


class FitSettingsIn(_Request):
    """Settings of the fit's runs (default: the model's own; tolerances no looser than rtol 1e-10)."""

    method: Method | None = None
    rtol: RelativeTolerance | None = None
    atol: AbsoluteTolerance | None = None
    max_step: MaxStep | None = None
    max_evaluations: int = Field(
        default=200, ge=1, le=MAX_EVALUATIONS, description="Runs of the model the fit may take, Jacobians included."
    )


class FitRequest(_Request):
    """A fit: the parameters to choose so that the model's series match measured data."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "model": EXAMPLE_MODEL,
                    "data": {"t": [0.1, 0.2, 0.3, 0.4], "series": {"x": [0.0004, 0.0027, 0.0069, 0.0104]}},
                    "fit": [{"parameter": "k", "min": 10.0, "max": 1000.0, "start": 50.0}],
                    "match": [{"series": "K.q", "column": "x", "weight": 1.0}],
                }
            ]
        },
    )

    model: ModelIn
    parameters: dict[str, Number] = Field(
        default_factory=dict, description="Other parameters to hold at these values in every run, by name."
    )
    data: FitDataIn
    fit: list[FitParameterIn] = Field(max_length=20, description="The parameters to fit (one or more).")
    match: list[FitMatchIn] = Field(max_length=50, description="The columns to match (one or more).")
    window: FitWindowIn = Field(default_factory=FitWindowIn)
    settings: FitSettingsIn = Field(default_factory=FitSettingsIn)
    run: RunId | None = None


class FitNote(BaseModel):
    """What the data cannot fix, in words."""

    kind: Literal["no-effect", "loose", "correlated"] = Field(
        description="no-effect: the parameter does not change the matched series; loose: its standard error "
        "is as large as its value; correlated: two parameters the data fix only in combination."
    )
    parameters: list[str]
    message: str


class FitCurves(BaseModel):
    """The fitted curves at the measured times in the window, beside the measurements."""

    t: list[float]
    series: dict[str, list[float]] = Field(description="Each matched series at the fitted values.")
    measured: dict[str, list[float]] = Field(description="Each matched column.")


class FitResultOut(BaseModel):
    """The fitted values and how well the data fix them."""

    model_config = ConfigDict(extra="allow")

    parameters: dict[str, float] = Field(description="The fitted values by name.")
    std: dict[str, float | None] = Field(
        description="Standard errors from the Jacobian at the fit, s^2 (J^T J)^-1 with s^2 = 2 cost / (m - n); "
        "null where the data do not fix the parameter (or m = n)."
    )
    correlation: list[list[float | None]] = Field(description="Correlations of the fitted parameters, in fit order.")
    cost: float = Field(description="1/2 the sum of the squared weighted residuals.")
    rms: dict[str, float] = Field(description="Each match's residual RMS in its column's unit, as 'series=column'.")
    evaluations: int = Field(description="Runs of the model, Jacobians included.")
    iterations: int
    message: str = Field(description="Why the optimiser stopped.")
    success: bool = Field(description="It converged (false: it used its evaluations first).")
    scales: dict[str, Literal["log", "linear"]]
    identifiability: list[FitNote]
    curves: FitCurves
    seconds: float


class FitStatus(BaseModel):
    """A fit and how far it has come; ``result`` once it is done."""

    id: str
    status: FitStatusName
    iteration: int = Field(description="Iterations of the optimiser so far.")
    cost: float | None = Field(default=None, description="The cost at the latest iteration.")
    evaluations: int = Field(description="Runs of the model so far.")
    created_at: str
    started_at: str | None = None
    finished_at: str | None = None
    seconds: float | None = None
    progress: str = Field(description="WebSocket address of the progress stream.")
    result: FitResultOut | None = None
    best: dict[str, float] | None = Field(
        default=None, description="A stopped fit (cancelled, or past its budget): the best values it had found."
    )
    detail: list[Problem] | None = Field(default=None, description="Why a failed fit failed.")


__all__: list[str] = [
    "FitDataIn",
    "FitMatchIn",
    "FitParameterIn",
    "FitRequest",
    "FitResultOut",
    "FitSettingsIn",
    "FitStatus",
    "FitWindowIn",
]
