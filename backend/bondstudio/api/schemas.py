"""Request and response models of the API: the wire schema, defined once.

The front end's TypeScript types are generated from the OpenAPI schema these produce. The model
document itself is ``bondstudio.model.ModelDocument`` (component ``ModelDocument``); requests carry
it as JSON data that :func:`bondstudio.model.parse_document` validates and migrates, so a document
of an older version is accepted too and every problem is reported with its element or bond.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PlainValidator

from bondstudio.elements import ElementType, ParameterSpec  # noqa: F401  (schema components)
from bondstudio.model import ModelDocument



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


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")


# -- library --------------------------------------------------------------------------------

class LibraryEntry(BaseModel):
    """A model of the library, as listed."""

    name: str = Field(description="Name to open it by: GET /api/library/{name}.")
    title: str
    description: str
    elements: int
    bonds: int
    parameters: int


# -- saved models ---------------------------------------------------------------------------

class SavedModelInfo(BaseModel):
    """A saved model, as listed."""

    id: str
    name: str
    created_at: str
    updated_at: str
    revision: int = Field(description="Number of the latest revision (the first is 1).")
    deleted_at: str | None = Field(None, description="When it went to the trash (then it can be restored).")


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
    name: str | None = Field(None, min_length=1, max_length=200, description="Defaults to the document's name.")
    message: str = Field("", max_length=2000, description="What this revision changes.")


class SaveModel(_Request):
    """Save a new revision of a model. Earlier revisions are kept."""

    model: ModelIn
    name: str | None = Field(None, min_length=1, max_length=200, description="Rename the model.")
    message: str = Field("", max_length=2000)
    base_revision: int | None = Field(
        None, ge=1,
        description="The revision this edit started from; refused (409) if someone saved since.",
    )


# -- analysis and simulation ------------------------------------------------------------------

class AnalyzeRequest(_Request):
    model: ModelIn


class SimulateRequest(_Request):
    """A simulation: the model, parameter overrides, time span and solver options."""

    model: ModelIn
    parameters: dict[str, Number] = Field(
        default_factory=dict, description="Model parameters to override, by name: {\"Ks1\": 2000}."
    )
    t_end: Number | None = Field(None, gt=0, description="End time in seconds (default: the model's).")
    points: int | None = Field(None, ge=2, description="Output points, evenly spaced from 0 to t_end.")
    method: str | None = Field(None, max_length=32, description="Integrator, e.g. LSODA, BDF, Radau, RK45.")
    rtol: Number | None = Field(None, gt=0, lt=1)
    atol: Number | None = Field(None, gt=0)
    max_step: Number | None = Field(None, gt=0)


Stroke = Literal["from", "to"]


class Health(BaseModel):
    ok: bool
    version: str
    store: str
    library: int = Field(description="Number of library models.")
