"""Request and response models of the power view and of parameter studies (part of the wire schema).

Kept apart from :mod:`bondstudio.api.schemas` so that the two families can grow independently;
both end up in the one OpenAPI schema the front end's types are generated from.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from bondstudio.analyses.study import MeasureKind
from bondstudio.api.errors import Problem
from bondstudio.api.schemas import EXAMPLE_MODEL, ModelIn, Number, RunRequest, SimulationSettings, _Request

# -- the power view ------------------------------------------------------------------------------

Role = Literal["input", "external", "stored", "dissipated"]


class PowerRequest(RunRequest):
    """A simulation whose power transactions are wanted: the body of ``/api/simulate`` without ``series``."""


class PowerRow(BaseModel):
    """One element's part in the energy balance over the run."""

    model_config = ConfigDict(extra="allow")

    element: str
    role: Role = Field(
        description="input (sources), external (what a non-conservative two-port draws "
        "from outside), stored (storage elements), dissipated (resistors)."
    )
    energy: float | None = Field(
        description="Energy through the element over the run, in J, in the sense "
        "of its role (for a storage element: its change of energy)."
    )
    peak_power: float | None = Field(description="Largest magnitude of its power, in W.")
    energy_start: float | None = Field(default=None, description="Storage only: stored energy at t = 0, in J.")
    energy_end: float | None = Field(default=None, description="Storage only: stored energy at t_end, in J.")


class PowerTotals(BaseModel):
    """Energies of the whole run, in J, and how well they balance."""

    model_config = ConfigDict(extra="allow")

    input: float | None
    external: float | None
    stored: float | None
    dissipated: float | None
    supplied: float | None = Field(description="input + external.")
    balance_error: float | None = Field(description="supplied - stored - dissipated.")
    relative_error: float | None = Field(description="|balance_error| over the input (or supplied) energy.")


class PowerResponse(BaseModel):
    """The power transactions of a run (Fig. 11 of the paper, for any model)."""

    t: list[float]
    series: dict[str, list[float | None]] = Field(
        description="Power by role over time, in W: input, external, stored, dissipated and the residual "
        "input + external - stored - dissipated."
    )
    elements: dict[str, list[float | None]] = Field(
        description="Each source's, two-port's, storage's and resistor's power over time, in the sense of its role."
    )
    table: list[PowerRow]
    totals: PowerTotals
    stats: dict[str, Any] = Field(description="method, nfev, seconds, points, t_end.")
    partial: bool = Field(
        default=False, description="The run was stopped (POST /api/runs/{run}/stop): the view is of t = 0..stopped_at."
    )
    stopped_at: float | None = Field(default=None, description="The last time a stopped run reached, in s.")


# -- parameter studies ---------------------------------------------------------------------------

StudyStatusName = Literal["queued", "running", "done", "failed", "cancelled"]


class AxisIn(_Request):
    """One axis of a study's grid: a parameter and its values, listed or as a range."""

    parameter: str = Field(min_length=1, max_length=200, description="A parameter of the model.")
    values: list[Number] | None = Field(
        default=None,
        min_length=1,
        max_length=10_000,
        description="The values, in order; or give start, stop and count.",
    )
    start: Number | None = None
    stop: Number | None = None
    count: int | None = Field(
        default=None, ge=1, le=10_000, description="Number of values from start to stop, both included."
    )
    spacing: Literal["linear", "log"] = Field(
        default="linear", description="log: evenly spaced in log10 (start, stop > 0)."
    )

    @model_validator(mode="after")
    def _values_or_range(self) -> AxisIn:
        ranged = [self.start is not None, self.stop is not None, self.count is not None]
        if self.values is not None and any(ranged):
            raise PydanticCustomError("axis", "give either values or start, stop and count, not both")
        if self.values is None:
            if self.start is None or self.stop is None or self.count is None:
                raise PydanticCustomError("axis", "give values, or all of start, stop and count")
            if self.spacing == "log" and not (self.start > 0 and self.stop > 0):
                raise PydanticCustomError("axis", "log spacing needs start and stop greater than 0")
        return self

    def _range(self) -> tuple[int, float, float]:
        """Count, start and stop of an axis given as a range (the validator saw all three)."""
        assert self.count is not None and self.start is not None and self.stop is not None
        return self.count, float(self.start), float(self.stop)

    def grid(self) -> tuple[float, ...]:
        """The values of the axis."""
        if self.values is not None:
            return tuple(float(v) for v in self.values)
        n, a, b = self._range()
        if n == 1:
            return (a,)
        if self.spacing == "log":
            la, lb = math.log10(a), math.log10(b)
            return tuple(10 ** (la + (lb - la) * i / (n - 1)) for i in range(n))
        return tuple(a + (b - a) * i / (n - 1) for i in range(n))

    def size(self) -> int:
        """Number of values of the axis."""
        return len(self.values) if self.values is not None else self._range()[0]


class MeasureIn(_Request):
    """What to measure of each run (see ``GET /api/studies/measures``)."""

    kind: MeasureKind
    signal: str | None = Field(
        default=None, max_length=200, description="Series measured, e.g. 'thetaA', 'F1', 'b3.P'."
    )
    other: str | None = Field(default=None, max_length=200, description="Second series of a *_difference measure.")


class StudySettingsIn(SimulationSettings):
    """Simulation settings of every run (default: the model's own)."""


class StudyRequest(_Request):
    """A parameter study: the model over a grid of one or two parameters, one measure per run."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "model": EXAMPLE_MODEL,
                    "axes": [
                        {"parameter": "k", "values": [100.0, 400.0]},
                        {"parameter": "b", "start": 1.0, "stop": 4.0, "count": 2},
                    ],
                    "measure": {"kind": "peak_abs", "signal": "K.q"},
                    "settings": {"t_end": 1.0, "points": 51},
                }
            ]
        },
    )

    model: ModelIn
    axes: list[AxisIn] = Field(min_length=1, max_length=2, description="One axis (a line) or two (a heat map).")
    measure: MeasureIn
    settings: StudySettingsIn = Field(default_factory=StudySettingsIn)
    parameters: dict[str, Number] = Field(
        default_factory=dict, description="Other parameters to override in every run, by name."
    )


class StudyAxisOut(BaseModel):
    parameter: str
    values: list[float]


class StudyFailure(BaseModel):
    """A run of the grid that failed (its value is null)."""

    model_config = ConfigDict(extra="allow")

    parameters: dict[str, float]
    diagnostics: list[dict[str, Any]]


class StudyMeasureOut(BaseModel):
    kind: str
    signal: str | None = None
    other: str | None = None


class StudyResultOut(BaseModel):
    """The values of a study on its grid."""

    axes: list[StudyAxisOut]
    measure: StudyMeasureOut
    values: list[float | None] = Field(
        description="Row-major: values[i * len(axes[1].values) + j] is the run at axes[0].values[i], "
        "axes[1].values[j]; null where the run failed or was cancelled."
    )
    shape: list[int]
    failures: list[StudyFailure]


class StudyStatus(BaseModel):
    """A study and how far it has come; ``result`` once it is done (or cancelled, with what ran)."""

    id: str
    status: StudyStatusName
    done: int = Field(description="Runs finished (successfully or not).")
    total: int = Field(description="Runs of the grid.")
    created_at: str
    started_at: str | None = None
    finished_at: str | None = None
    seconds: float | None = Field(default=None, description="Wall-clock seconds from start to finish (or so far).")
    progress: str = Field(description="WebSocket address of the progress stream.")
    result: StudyResultOut | None = None
    detail: list[Problem] | None = Field(default=None, description="Why a failed study failed.")


class MeasureInfo(BaseModel):
    kind: MeasureKind
    description: str
    needs: list[Literal["signal", "other"]] = Field(description="The fields of measure this kind needs.")
