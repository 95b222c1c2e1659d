"""The model document, version 2: the one input of every stage.

A document is JSON with a versioned envelope (``format``, ``version``). Everything that the
engine reads (parameters, elements, bonds, observers, outputs) is kept apart from what only the
editor and the 3D view read (``layout``, ``plots``, ``scene``), so causality, equations and simulation never see positions.

Element ids, bond ids, parameter, observer and output names are identifiers, because expressions
refer to them (``JA.f``, ``b3.e``, ``Ks1``, ``thetaA``).
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from bondstudio.core import units
from bondstudio.model.datasets import Dataset
from bondstudio.model.scene import Scene
from bondstudio.model.settings import Simulation

FORMAT = "bondstudio-model"
VERSION = 2

IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
#: Names that expressions reserve: time, the constant pi and an element's own variables in its law.
RESERVED_NAMES = frozenset({"t", "pi", "e", "f", "p", "q", "inf", "nan"})

Identifier = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        pattern=IDENTIFIER.pattern,
        description="A name usable in expressions: a letter or _, then letters, digits or _.",
    ),
]
#: A number, or an expression in the safe expression language (see ``docs/model-format.md``).
Value = float | str
#: A parameter of an element: a value, or for an element on a vector bond a vector (the diagonal)
#: or a matrix (a list of rows), e.g. the inertia tensor of I: [I_C] or the modulus of MTF: [r x].
ParameterValue = Value | list[Value] | list[list[Value]]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class Parameter(_Strict):
    """A named model parameter: what sliders and ``--set NAME=VALUE`` change."""

    value: Value = Field(description="A number, or an expression of other parameters.")
    unit: str = Field(default="", description="SI unit, e.g. 'kg m^2', 'N/m'.")
    description: str = ""
    min: float | None = Field(default=None, description="Lower end of the slider.")
    max: float | None = Field(default=None, description="Upper end of the slider.")

    @model_validator(mode="after")
    def _value_with_unit(self) -> Parameter:
        """A value written with a unit (``"10 mm"``, ``"5 N/mm"``) becomes a number in the
        parameter's unit, or in the SI base unit of its dimension when the parameter has none."""
        text = self.value
        if not isinstance(text, str):
            return self
        written = units.value_with_unit(text)
        if written is None:
            return self
        number, unit = written
        try:
            if self.unit.strip():
                self.value = units.convert(number, unit, self.unit)
            else:
                self.value = number * units.si_factor(unit)
                self.unit = units.base_unit(units.dimension(unit))
        except units.UnitError as exc:
            shown = text if len(text) <= 40 else text[:40] + "..."
            raise ValueError(f"the value {shown!r} is not in the parameter's unit: {exc}") from None
        return self


#: How firmly a causality preference holds: "fixed" (a hard constraint: the stroke stays, a
#: conflict is named) or "preferred" (taken when the graph allows it, as 20-sim's preferences).
Strength = Literal["fixed", "preferred"]


class StorageCausality(_Strict):
    """A storage element's (I, C) causality chosen by hand: integral or derivative, fixed or preferred.

    Without it a storage element prefers integral causality."""

    kind: Literal["integral", "derivative"] = Field(description="Integral (it has a state) or derivative causality.")
    strength: Strength = Field(default="preferred", description="'fixed' always holds; 'preferred' when possible.")


class BondCausality(_Strict):
    """A bond's causal stroke chosen by hand: at its ``from`` or ``to`` end, fixed or preferred.

    Without it the bond is indifferent: SCAP places its stroke."""

    stroke: Literal["from", "to"] = Field(description="The end of the bond that bears the causal stroke.")
    strength: Strength = Field(default="fixed", description="'fixed' always holds; 'preferred' when possible.")


class Element(_Strict):
    """One bond-graph element: a source, a storage, a resistor, a two-port or a junction."""

    id: Identifier
    type: str = Field(description="An element type of the library: Se, Sf, I, C, R, TF, GY, MTF, MGY, NCTF, 0, 1.")
    label: str | None = Field(
        default=None, description="Text shown after the type on the canvas, e.g. 'JA' in 'I: JA'."
    )
    parameters: dict[str, ParameterValue] = Field(
        default_factory=dict,
        description="Values of the element type's parameters and laws, each a number or an expression "
        "(on a vector bond also a vector or a matrix, as a list of rows).",
    )
    initial: Value | list[Value] | None = Field(
        default=None,
        description="Initial state of a storage element: momentum p of an I, displacement q of a C "
        "(a vector on a vector bond).",
    )
    module: Identifier | None = Field(
        default=None, description="For type 'module': the name of a submodel in 'modules'."
    )
    points: dict[Identifier, list[Value]] | None = Field(
        default=None,
        description="For a RigidBody: the points (body frame, from the centre of mass) where forces act; "
        "each becomes a port of dimension 3.",
    )
    causality: StorageCausality | None = Field(
        default=None,
        description="Storage elements (I, C) only: integral or derivative causality, fixed or preferred "
        "(default: integral preferred).",
    )
    description: str = ""


class Bond(_Strict):
    """A power bond. Its direction is the direction of positive power: ``from`` gives, ``to`` takes."""

    id: Identifier
    from_: Identifier = Field(alias="from", description="Element that gives power (tail of the half-arrow).")
    to: Identifier = Field(description="Element that takes power (head of the half-arrow).")
    from_port: str | None = Field(
        default=None, description="Port of a two-port element or module at the tail, e.g. 'p1'."
    )
    to_port: str | None = Field(
        default=None, description="Port of a two-port element or module at the head, e.g. 'p2'."
    )
    dimension: int = Field(
        default=1,
        ge=1,
        le=12,
        description="1 for a scalar bond; n for a vector bond (multibond) of n scalar bonds, power e^T f.",
    )
    causality: BondCausality | None = Field(
        default=None, description="The causal stroke chosen by hand (fixed or preferred); none: SCAP places it."
    )


class Observer(_Strict):
    """A named integral, e.g. a joint angle as the integral of its junction's flow."""

    name: Identifier
    integrand: str = Field(description="Expression to integrate over time, e.g. 'jA.f'.")
    initial: Value = Field(default=0.0, description="Value at t = 0.")
    unit: str = ""
    description: str = ""


class Output(_Strict):
    """A named output: an expression evaluated on the result, e.g. a string tension or a power."""

    expression: str
    unit: str = ""
    description: str = ""


class Plot(_Strict):
    """A plot the editor opens by default: a title and the signals it shows."""

    title: str
    signals: list[str]
    figure: str | None = Field(default=None, description="The paper figure the plot reproduces, e.g. 'Fig. 9'.")


class Port(_Strict):
    """A port of a submodel: the inner element (and its port) that an outer bond attaches to."""

    element: Identifier
    port: str | None = None
    dimension: int = Field(default=1, ge=1, le=12)


class Submodel(_Strict):
    """A bond graph in its own right, used by reference (element type 'module') with its own
    parameters; its names are prefixed with the instance id (``link1__m``) when it is used."""

    description: str = ""
    parameters: dict[Identifier, Parameter] = Field(default_factory=dict)
    elements: list[Element] = Field(default_factory=list)
    bonds: list[Bond] = Field(default_factory=list)
    observers: list[Observer] = Field(default_factory=list)
    outputs: dict[Identifier, Output] = Field(default_factory=dict)
    ports: dict[Identifier, Port] = Field(default_factory=dict)


#: The physical domain a document's bonds are in: the editor shows efforts, flows and element
#: parameters in its units (rotation: N·m and rad/s, ...); "generic" shows the derived names
#: (effort*time/flow). Never read by the engine.
Domain = Literal["generic", "rotation", "translation", "electrical", "hydraulic"]


class ModelDocument(_Strict):
    """A whole model document (format ``bondstudio-model``, version 2)."""

    format: Literal["bondstudio-model"] = FORMAT
    version: Literal[2] = VERSION
    name: str = Field(min_length=1, max_length=200)
    description: str = ""
    parameters: dict[Identifier, Parameter] = Field(default_factory=dict)
    elements: list[Element] = Field(default_factory=list)
    bonds: list[Bond] = Field(default_factory=list)
    observers: list[Observer] = Field(default_factory=list)
    outputs: dict[Identifier, Output] = Field(default_factory=dict)
    modules: dict[Identifier, Submodel] = Field(
        default_factory=dict, description="Submodels used by elements of type 'module'."
    )
    datasets: dict[Identifier, Dataset] = Field(
        default_factory=dict,
        description="Measured data sets: named tables of a time column and named columns, read in "
        "expressions as NAME.COLUMN at the current time (see bondstudio.model.datasets).",
    )
    simulation: Simulation = Field(default_factory=Simulation)
    domain: Domain = Field(
        default="generic",
        description="The physical domain whose units the editor shows (rotation: N·m, rad/s; translation: N, "
        "m/s; electrical: V, A; hydraulic: Pa, m³/s); 'generic' for derived names. Never read by the engine.",
    )
    plots: list[Plot] = Field(default_factory=list)
    layout: dict[str, Any] = Field(
        default_factory=dict, description="Editor-only data (positions); never read by the engine."
    )
    scene: Scene | None = Field(
        default=None,
        description="What the 3D view shows (links, joints, pulleys, string-tubes) and which "
        "result variables move it; never read by the engine (see bondstudio.model.scene).",
    )

    @field_validator("parameters")
    @classmethod
    def _no_reserved_parameter(cls, parameters: dict[str, Parameter]) -> dict[str, Parameter]:
        for name in parameters:
            if name in RESERVED_NAMES:
                raise ValueError(f"parameter name {name!r} is reserved in expressions; rename it")
        return parameters

    @field_validator("datasets")
    @classmethod
    def _datasets_own_names(cls, datasets: dict[str, Dataset], info: ValidationInfo) -> dict[str, Dataset]:
        # NAME.COLUMN must say which thing it reads: a data set's name is nobody else's
        taken: dict[str, str] = {}
        for kind, names in (
            ("element", [e.id for e in info.data.get("elements", [])]),
            ("bond", [b.id for b in info.data.get("bonds", [])]),
            ("parameter", list(info.data.get("parameters", {}))),
            ("observer", [o.name for o in info.data.get("observers", [])]),
            ("output", list(info.data.get("outputs", {}))),
        ):
            taken.update({name: kind for name in names if name not in taken})
        for name in datasets:
            if name in RESERVED_NAMES:
                raise ValueError(f"data set name {name!r} is reserved in expressions; rename it")
            if name in taken:
                kind = taken[name]
                article = "an" if kind[0] in "eo" else "a"
                raise ValueError(f"data set name {name!r} is already the name of {article} {kind}; rename one of them")
        return datasets

    def to_json_dict(self) -> dict[str, Any]:
        """The document as plain JSON data, with ``from`` spelled as in the file."""
        return self.model_dump(mode="json", by_alias=True, exclude_none=True)


def json_schema() -> dict[str, Any]:
    """The JSON Schema of the current document version (exported to ``docs/model.schema.json``)."""
    return ModelDocument.model_json_schema(by_alias=True)
