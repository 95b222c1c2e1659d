"""Request and response models of the API: the wire schema, defined once.

The front end's TypeScript types are generated from the OpenAPI schema these produce. The model
document itself is ``bondstudio.model.ModelDocument`` (component ``ModelDocument``); requests carry
it as JSON data that :func:`bondstudio.model.parse_document` validates and migrates, so a document
of an older version is accepted too and every problem is reported with its element or bond.
"""

from __future__ import annotations

import unicodedata
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, field_validator

from bondstudio.elements.types import ElementType, ParameterSpec  # noqa: F401  (schema components)
from bondstudio.model import ModelDocument
from bondstudio.model.settings import SimulationSettings
from bondstudio.services.stopping import RUN_ID_PATTERN


def _json_object(value: Any) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ValueError("a model document must be a JSON object")
    return value


#: A model document in a request: JSON data, documented as the ``ModelDocument`` schema and
#: validated by ``parse_document`` in the route (which migrates and names elements at fault).
ModelIn = Annotated[
    dict[str, Any],
    PlainValidator(_json_object, json_schema_input_type=ModelDocument),
    Field(description="A model document (format bondstudio-model); older versions are migrated."),
]

Number = Annotated[float, Field(allow_inf_nan=False)]

#: The id a client gives a heavy request so that it can stop it (``POST /api/runs/{run}/stop``).
RunId = Annotated[
    str,
    Field(
        pattern=RUN_ID_PATTERN,
        description="An id of this client's choosing (8-64 characters of A-Z, a-z, 0-9, _ and -; a random "
        "128-bit token, as it is a capability): while the work is in flight, POST /api/runs/{run}/stop stops "
        "it, and a simulation then answers what it computed so far with partial: true.",
        examples=["c0ffee5a1b2c4d6e8f90a1b2c3d4e5f6"],
    ),
]


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")


# -- library --------------------------------------------------------------------------------


class SketchNode(BaseModel):
    """An element of a sketch: where it sits (document units, as the layout) and whether it is a junction."""

    x: float
    y: float
    junction: bool


class GraphSketch(BaseModel):
    """A graph drawn small, with no text: its elements' places and its bonds (model/sketch.py)."""

    nodes: list[SketchNode] = Field(description="At most 80 elements, in the document's order.")
    bonds: list[tuple[int, int]] = Field(description="At most 120 bonds, each the indices of its nodes (from, to).")
    more: bool = Field(description="The graph has more elements or bonds than the sketch shows.")


class LibraryEntry(BaseModel):
    """A model of the library, as listed."""

    name: str = Field(description="Name to open it by: GET /api/library/{name}.")
    title: str
    description: str
    elements: int
    bonds: int
    parameters: int
    sketch: GraphSketch


# -- saved models ---------------------------------------------------------------------------


class SavedModelInfo(BaseModel):
    """A saved model, as listed."""

    id: str
    name: str
    created_at: str
    updated_at: str
    revision: int = Field(description="Number of the latest revision (the first is 1).")
    deleted_at: str | None = Field(default=None, description="When it went to the trash (then it can be restored).")
    sketch: GraphSketch | None = Field(default=None, description="A small picture of its graph (with ?sketches=true).")


class RevisionInfo(BaseModel):
    """One revision of a saved model, without its document."""

    number: int
    created_at: str
    message: str
    size: int = Field(description="Bytes of the stored document.")
    sha256: str


class SavedModelOut(SavedModelInfo):
    """A saved model with one revision's document."""

    opened_revision: int = Field(description="The revision whose document this is.")
    message: str = ""
    document: ModelDocument


class CreateModel(_Request):
    """Save a new model."""

    model: ModelIn
    name: str | None = Field(default=None, min_length=1, max_length=200, description="Defaults to the document's name.")
    message: str = Field(default="", max_length=2000, description="What this revision changes.")


class RenameModel(_Request):
    """Rename a saved model (no new revision: the name is the model's)."""

    name: str = Field(min_length=1, max_length=200, description="The new name: one line of text.")

    @field_validator("name")
    @classmethod
    def _one_line(cls, name: str) -> str:
        name = name.strip()
        if not name:
            raise ValueError("the name is blank: give the model a name")
        if any(unicodedata.category(c) in ("Cc", "Zl", "Zp") for c in name):
            raise ValueError("a name is one line of text: remove its line breaks and control characters")
        return name


class SaveModel(_Request):
    """Save a new revision of a model. Earlier revisions are kept."""

    model: ModelIn
    name: str | None = Field(default=None, min_length=1, max_length=200, description="Rename the model.")
    message: str = Field(default="", max_length=2000)
    base_revision: int | None = Field(
        default=None,
        ge=1,
        description="The revision this edit started from; refused (409) if someone saved since.",
    )


# -- analysis and simulation ------------------------------------------------------------------

#: A small model for the examples of the OpenAPI page: a driven mass-spring-damper.
EXAMPLE_MODEL: dict[str, Any] = {
    "format": "bondstudio-model",
    "version": 1,
    "name": "Driven mass-spring-damper",
    "parameters": {
        "m": {"value": 1.0, "unit": "kg"},
        "k": {"value": 100.0, "unit": "N/m"},
        "b": {"value": 2.0, "unit": "N s/m"},
    },
    "elements": [
        {"id": "F", "type": "Se", "parameters": {"effort": "sin(10*t)"}},
        {"id": "J", "type": "1"},
        {"id": "M", "type": "I", "parameters": {"inertance": "m"}},
        {"id": "K", "type": "C", "parameters": {"stiffness": "k"}},
        {"id": "D", "type": "R", "parameters": {"resistance": "b"}},
    ],
    "bonds": [
        {"id": "b1", "from": "F", "to": "J"},
        {"id": "b2", "from": "J", "to": "M"},
        {"id": "b3", "from": "J", "to": "K"},
        {"id": "b4", "from": "J", "to": "D"},
    ],
}


class AnalyzeRequest(_Request):
    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [{"model": EXAMPLE_MODEL}]})

    model: ModelIn


class RunRequest(SimulationSettings):
    """What every simulation request carries: the model, parameter overrides, time span and
    solver options (``/api/simulate``, ``/api/power``)."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [{"model": EXAMPLE_MODEL, "parameters": {"k": 400.0}, "t_end": 2.0, "points": 201}]
        },
    )

    model: ModelIn
    parameters: dict[str, Number] = Field(
        default_factory=dict, description='Model parameters to override, by name: {"Ks1": 2000}.'
    )
    run: RunId | None = None


class SimulateRequest(RunRequest):
    """A simulation: the model, parameter overrides, time span and solver options."""

    series: list[str] | None = Field(
        default=None, max_length=10_000, description='Answer only these series (default: all), e.g. ["thetaA", "b3.e"].'
    )


Stroke = Literal["from", "to"]


class Health(BaseModel):
    ok: bool
    version: str
    store: str
    library: int = Field(description="Number of library models.")


# -- analysis -----------------------------------------------------------------------------------


class _Open(BaseModel):
    # Engine results may grow new keys; the schema lists the ones clients rely on.
    model_config = ConfigDict(extra="allow")


class StepBond(_Open):
    bond: str
    stroke: Stroke = Field(description="The end of the bond that bears the causal stroke.")
    via: str | None = Field(default=None, description="The element that propagated this stroke.")


class CausalStep(_Open):
    """One step of the sequential causality assignment procedure (SCAP), in order."""

    index: int
    rule: str = Field(description="e.g. 'source', 'storage-integral', 'storage-derivative', 'resistor'.")
    element: str | None = None
    reason: str
    bonds: list[StepBond] = Field(default_factory=list)


class StateInfo(_Open):
    name: str = Field(description="Series name of the state, e.g. 'JA.p', or an observer's name.")
    kind: str = Field(description="'p' (momentum of an I), 'q' (displacement of a C) or 'observer'.")
    element: str | None = None


class Equation(_Open):
    state: str
    latex: str


class Definition(_Open):
    name: str
    latex: str


class Diagnostic(_Open):
    """A problem or remark about the model; fields are paths in the document (``elements[2].type``)."""

    code: str
    message: str
    severity: Literal["error", "warning", "info"] = "error"
    elements: list[str] = Field(default_factory=list)
    bonds: list[str] = Field(default_factory=list)
    field: str | None = None
    hint: str | None = None


class AnalyzeResponse(_Open):
    """Causality, the SCAP steps, the state equations and the diagnostics of a model."""

    ok: bool = Field(description="True when the model can be simulated.")
    causality: dict[str, Stroke] = Field(description="Bond id -> the end bearing the causal stroke.")
    storage: dict[str, Literal["integral", "derivative"]] = Field(
        default_factory=dict, description="Storage element id -> its causality."
    )
    steps: list[CausalStep]
    states: list[StateInfo]
    equations: list[Equation] = Field(description="State equations in LaTeX, one per state.")
    definitions: list[Definition] = Field(description="Auxiliary variables the equations use, in LaTeX.")
    diagnostics: list[Diagnostic]


class ValidateResponse(BaseModel):
    """Whether a document is a model that can be simulated, and every problem found."""

    ok: bool = Field(description="True when the model has no errors (warnings allowed).")
    diagnostics: list[Diagnostic] = Field(description="Errors and warnings; fields are paths in the document.")


# -- simulation ---------------------------------------------------------------------------------


class SimulateResponse(BaseModel):
    """Time series by name: states, observers, outputs, each bond's e, f and P, storage energies."""

    t: list[float]
    series: dict[str, list[float | None]] = Field(
        description="Series by name (the CLI's CSV columns, plus each bond's P and storage E); null where not finite."
    )
    columns: list[str] = Field(description="The CSV column order (after t).")
    stats: dict[str, Any] = Field(description="method, nfev, seconds, points, t_end.")
    partial: bool = Field(
        default=False, description="The run was stopped (POST /api/runs/{run}/stop): the series end at stopped_at."
    )
    stopped_at: float | None = Field(default=None, description="The last time a stopped run reached, in s.")
