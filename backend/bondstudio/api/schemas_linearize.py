"""Request and response models of ``POST /api/linearize`` (part of the wire schema).

Kept apart from :mod:`bondstudio.api.schemas`, like the power view's; all end up in the one
OpenAPI schema the editor's types are generated from. The engine side is
:mod:`bondstudio.analyses.linearize`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from bondstudio.analyses.linearize import DEFAULT_COUNT, MAX_FREQUENCIES, FrequencyGrid, OperatingPoint
from bondstudio.api.schemas import EXAMPLE_MODEL, ModelIn, Number, RunId, _Request

#: The most inputs and outputs one request may name.
MAX_INPUTS = 50
MAX_OUTPUTS = 200

SeriesName = Annotated[str, Field(min_length=1, max_length=200)]


class AtTime(_Request):
    """The operating point: the state at time ``t`` of a run (simulated from t = 0), or with
    ``equilibrium`` the equilibrium with the sources held at their value at ``t``."""

    t: Number = Field(default=0.0, ge=0, description="Seconds from the start of a run.")
    equilibrium: bool = Field(default=False, description="Solve for the equilibrium instead of simulating to t.")


def _equilibrium_word(value: Any) -> Any:
    """``"equilibrium"`` is short for ``{"t": 0, "equilibrium": true}``."""
    return {"t": 0.0, "equilibrium": True} if value == "equilibrium" else value


#: ``at``: a time (an object) or the word "equilibrium"; validated as an AtTime.
At = Annotated[AtTime, BeforeValidator(_equilibrium_word, json_schema_input_type=AtTime | Literal["equilibrium"])]


class FrequenciesIn(_Request):
    """A log grid of angular frequencies (rad/s); start and stop default to a decade beyond the
    slowest and fastest eigenvalues."""

    start: Number | None = Field(default=None, gt=0, description="Lowest angular frequency, rad/s.")
    stop: Number | None = Field(default=None, gt=0, description="Highest angular frequency, rad/s.")
    count: int = Field(default=DEFAULT_COUNT, ge=2, le=MAX_FREQUENCIES, description="Frequencies of the grid.")

    def grid(self) -> FrequencyGrid:
        return FrequencyGrid(self.start, self.stop, self.count)


class LinearizeOptions(_Request):
    """What to linearise about and for: inputs, outputs, the operating point, the frequencies
    (the live channel's ``linearize`` field; ``POST /api/linearize`` adds the model)."""

    inputs: list[SeriesName] = Field(
        default_factory=list, max_length=MAX_INPUTS, description="Source elements (Se, Sf): their effort or flow."
    )
    outputs: list[SeriesName] = Field(
        default_factory=list,
        max_length=MAX_OUTPUTS,
        description='Result series: states, outputs, BOND.e, BOND.f, e.g. ["thetaP", "b3.e"].',
    )
    at: At = Field(
        default_factory=AtTime,
        description='{"t": T} (default t = 0), {"t": T, "equilibrium": true} or "equilibrium" (t = 0).',
    )
    frequencies: FrequenciesIn = Field(default_factory=FrequenciesIn)

    def point(self) -> OperatingPoint:
        return OperatingPoint(float(self.at.t), self.at.equilibrium)

    def arguments(self, parameters: dict[str, float]) -> dict[str, Any]:
        """The engine's keyword arguments, with these parameter overrides."""
        return {
            "parameters": dict(parameters),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "at": self.point(),
            "frequencies": self.frequencies.grid(),
        }


class LinearizeRequest(LinearizeOptions):
    """A model to linearise, the sources taken as inputs, the series taken as outputs and where."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "model": EXAMPLE_MODEL,
                    "inputs": [],
                    "outputs": ["K.q"],
                    "at": "equilibrium",
                    "frequencies": {"start": 0.1, "stop": 1000.0, "count": 200},
                }
            ]
        },
    )

    model: ModelIn
    parameters: dict[str, Number] = Field(default_factory=dict, description='Parameters to override: {"Ks1": 2000}.')
    run: RunId | None = None


Complex = tuple[float, float]


class ModeOut(BaseModel):
    """One mode: a real eigenvalue or a conjugate pair (given with Im >= 0)."""

    eigenvalue: Complex = Field(description="[re, im], 1/s.")
    frequency: float = Field(description="Natural frequency |lambda|, rad/s.")
    damped_frequency: float = Field(description="|Im lambda|, rad/s.")
    damping: float | None = Field(description="Damping ratio -Re/|lambda| (null for lambda = 0).")
    shape: dict[str, Complex] = Field(description="The eigenvector by state, [re, im], largest entry 1.")
    participation: dict[str, float] = Field(description="Each state's participation factor; they sum to 1.")


class ResponseOut(BaseModel):
    """One input/output pair: its frequency response and transfer function."""

    input: str
    output: str
    magnitude: list[float | None] = Field(description="|G(j omega)|, absolute (not dB), at each frequency.")
    phase: list[float | None] = Field(description="Phase of G(j omega) in degrees, unwrapped.")
    poles: list[Complex]
    zeros: list[Complex] = Field(description="The invariant zeros of the pair.")
    gain: float | None = Field(description="k of G(s) = k prod(s - z) / prod(s - p).")


class TimeScalesOut(BaseModel):
    """Time scales from the eigenvalues, in seconds: 1/|Re| of a real one, the period of an oscillatory one."""

    slowest: float | None
    fastest: float | None


class PointOut(BaseModel):
    t: float
    state: dict[str, float] = Field(description="The state linearised about.")


class NoteOut(BaseModel):
    """A remark on the linearisation: a piecewise law's branch or kink, a non-isolated equilibrium."""

    model_config = ConfigDict(extra="allow")

    code: str
    message: str
    severity: str
    elements: list[str]
    bonds: list[str]
    field: str | None = None
    hint: str | None = None


class LinearizeResponse(BaseModel):
    """dx = A dx + B du, dy = C dx + D du about the operating point, and what follows from it."""

    states: list[str]
    inputs: list[str]
    outputs: list[str]
    at: PointOut
    A: list[list[float]]
    B: list[list[float]]
    C: list[list[float]]
    D: list[list[float]]
    jacobian: Literal["exact", "finite-differences"] = Field(description="How A..D were found.")
    eigenvalues: list[Complex]
    modes: list[ModeOut]
    frequency: list[float] = Field(description="Angular frequencies of the responses, rad/s.")
    responses: list[ResponseOut]
    time_scales: TimeScalesOut
    notes: list[NoteOut]
