"""The model document, version 1: the one input of every stage.

A document is JSON with a versioned envelope (``format``, ``version``). Everything that the
engine reads (parameters, elements, bonds, observers, outputs) is kept apart from what only the
editor reads (``layout``, ``plots``), so causality, equations and simulation never see positions.

Element ids, bond ids, parameter, observer and output names are identifiers, because expressions
refer to them (``JA.f``, ``b3.e``, ``Ks1``, ``thetaA``).
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from bondstudio.model.scene import Scene

FORMAT = "bondstudio-model"
VERSION = 1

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


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class Parameter(_Strict):
    """A named model parameter: what sliders and ``--set NAME=VALUE`` change."""

    value: Value = Field(description="A number, or an expression of other parameters.")
    unit: str = Field("", description="SI unit, e.g. 'kg m^2', 'N/m'.")
    description: str = ""
    min: float | None = Field(None, description="Lower end of the slider.")
    max: float | None = Field(None, description="Upper end of the slider.")


class Element(_Strict):
    """One bond-graph element: a source, a storage, a resistor, a two-port or a junction."""

    id: Identifier
    type: str = Field(description="An element type of the library: Se, Sf, I, C, R, TF, GY, MTF, MGY, NCTF, 0, 1.")
    label: str | None = Field(None, description="Text shown after the type on the canvas, e.g. 'JA' in 'I: JA'.")
    parameters: dict[str, Value] = Field(
        default_factory=dict,
        description="Values of the element type's parameters and laws, each a number or an expression.",
    )
    initial: Value | None = Field(
        None, description="Initial state of a storage element: momentum p of an I, displacement q of a C."
    )
    description: str = ""


class Bond(_Strict):
    """A power bond. Its direction is the direction of positive power: ``from`` gives, ``to`` takes."""

    id: Identifier
    from_: Identifier = Field(alias="from", description="Element that gives power (tail of the half-arrow).")
    to: Identifier = Field(description="Element that takes power (head of the half-arrow).")
    from_port: str | None = Field(None, description="Port of a two-port element at the tail: 'p1' or 'p2'.")
    to_port: str | None = Field(None, description="Port of a two-port element at the head: 'p1' or 'p2'.")


class Observer(_Strict):
    """A named integral, e.g. a joint angle as the integral of its junction's flow."""

    name: Identifier
    integrand: str = Field(description="Expression to integrate over time, e.g. 'jA.f'.")
    initial: Value = Field(0.0, description="Value at t = 0.")
    unit: str = ""
    description: str = ""


class Output(_Strict):
    """A named output: an expression evaluated on the result, e.g. a string tension or a power."""

    expression: str
    unit: str = ""
    description: str = ""


class Simulation(_Strict):
    """Default simulation settings of the model (each can be overridden per run)."""

    t_end: float = Field(1.0, gt=0)
    points: int = Field(501, ge=2)
    method: str = "LSODA"
    rtol: float = Field(1e-8, gt=0)
    atol: float = Field(1e-10, gt=0)
    max_step: float | None = Field(None, gt=0)


class Plot(_Strict):
    """A plot the editor opens by default: a title and the signals it shows."""

    title: str
    signals: list[str]
    figure: str | None = Field(None, description="The paper figure the plot reproduces, e.g. 'Fig. 9'.")


class ModelDocument(_Strict):
    """A whole model document (format ``bondstudio-model``, version 1)."""

    format: Literal["bondstudio-model"] = FORMAT
    version: Literal[1] = VERSION
    name: str = Field(min_length=1, max_length=200)
    description: str = ""
    parameters: dict[Identifier, Parameter] = Field(default_factory=dict)
    elements: list[Element] = Field(default_factory=list)
    bonds: list[Bond] = Field(default_factory=list)
    observers: list[Observer] = Field(default_factory=list)
    outputs: dict[Identifier, Output] = Field(default_factory=dict)
    simulation: Simulation = Field(default_factory=Simulation)
    plots: list[Plot] = Field(default_factory=list)
    layout: dict[str, Any] = Field(
        default_factory=dict, description="Editor-only data (positions); never read by the engine."
    )
    scene: Scene | None = Field(
        None, description="What the 3D view shows (links, joints, pulleys, string-tubes) and which "
        "result variables move it; never read by the engine (see bondstudio.model.scene).",
    )

    @field_validator("parameters")
    @classmethod
    def _no_reserved_parameter(cls, parameters: dict[str, Parameter]) -> dict[str, Parameter]:
        for name in parameters:
            if name in RESERVED_NAMES:
                raise ValueError(f"parameter name {name!r} is reserved in expressions; rename it")
        return parameters

    def to_json_dict(self) -> dict[str, Any]:
        """The document as plain JSON data, with ``from`` spelled as in the file."""
        return self.model_dump(mode="json", by_alias=True, exclude_none=True)


def json_schema() -> dict[str, Any]:
    """The JSON Schema of the current document version (exported to ``docs/model.schema.json``)."""
    return ModelDocument.model_json_schema(by_alias=True)
