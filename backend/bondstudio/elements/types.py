"""The element library, as data, defined once: the element types (``ELEMENT_TYPES``).

Words: an *element type* (``Se``, ``I``, ``0``, ``RigidBody``...) is described by its *spec*, an
``ElementType``; the *element library* is the set of them (``ELEMENT_TYPES`` and the module types,
served by ``GET /api/elements``), not to be confused with the *model library*, the folder of
model documents (``bondstudio.store.library.ModelLibrary``, ``GET /api/library``).

Each element type declares its ports, its parameters (with units and defaults) and its causality
rule (by name: the rules' behaviour is in ``bondstudio.pipeline.laws``). The engine reads this
table; the API serves it (``GET /api/elements``) and the editor builds
its palette and parameter forms from it, so nothing here is written a second time.

Port names: one-port elements have the single port ``p``; two-ports (TF, GY, MTF, MGY, NCTF) have
``p1`` and ``p2``; junctions take any number of bonds and name no ports.

Module types (category ``module``: ``RigidBody``, ``CompliantJoint``) are described with the same
``ElementType``, plus their ports' dimensions (``module_ports``) and, for a RigidBody, the
``points`` that each become a port. Their table lives beside the functions that build their inner
graphs (``bondstudio.elements.modules``); ``ELEMENT_TYPES`` and ``element_type`` hold only the primitive
elements that a flattened graph is made of.

Laws of two-ports, written for bonds taking power in at ``p1`` and giving it out at ``p2``
(a bond drawn the other way flips the sign of its flow in the law):

- TF, MTF: ``e1 = m e2``, ``f2 = m f1`` (power conserving)
- GY, MGY: ``e1 = r f2``, ``e2 = r f1`` (power conserving)
- NCTF: ``f2 = m f1``, ``e1 = alpha m e2`` (non-conservative: only the fraction ``alpha`` of the
  effort is fed back; with ``alpha = 1`` it is a TF)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import cached_property
from typing import Any, Literal

Category = Literal["source", "storage", "resistor", "two-port", "junction", "module"]
CausalityRule = Literal[
    "fixed-effort",  # Se: imposes effort
    "fixed-flow",  # Sf: imposes flow
    "preferred-integral",  # I, C: integral causality preferred, derivative when forced
    "indifferent",  # R: either
    "transformer",  # TF, MTF, NCTF: effort in on one port, out on the other
    "gyrator",  # GY, MGY: both ports alike
    "common-effort",  # 0-junction: exactly one bond brings the effort
    "common-flow",  # 1-junction: exactly one bond brings the flow
    "module",  # a module type: the elements of its inner graph take causality as in any graph
]


@dataclass(frozen=True)
class ParameterSpec:
    """A parameter or law of an element type."""

    name: str
    description: str
    unit: str
    #: A number or an expression; a vector (one entry per component) for ``dimension`` > 1.
    default: float | str | list[float | str] | None = None
    kind: Literal["value", "law"] = "value"
    #: Names of the element's own variables that a law may use, besides model names.
    variables: tuple[str, ...] = ()
    #: Parameters sharing a ``choice`` are alternatives: exactly one of them is given.
    choice: str | None = None
    #: 1 for a scalar; n for a vector of n values (one value stands for all n).
    dimension: int = 1
    #: The element must give it (a new element starts with the default).
    required: bool = False


@dataclass(frozen=True)
class PortSpec:
    """A named port of a module type and the dimension of the bonds it takes."""

    name: str
    dimension: int
    description: str


@dataclass(frozen=True)
class PointsSpec:
    """Ports that come from an element's ``points``: one port per point, named as the point."""

    dimension: int
    unit: str
    description: str
    #: The points a new element starts with: name -> coordinates.
    default: dict[str, list[float]]


@dataclass(frozen=True)
class ElementType:
    """An element type's spec: what the type is, as data (what it does is its entry in
    ``bondstudio.pipeline.laws.ELEMENT_LAWS``, checked against this table)."""

    #: The type's name, as a document's element gives it (``"type": "C"``).
    type: str
    name: str
    category: Category
    causality: CausalityRule
    causality_description: str
    description: str
    ports: tuple[str, ...] = ("p",)
    parameters: tuple[ParameterSpec, ...] = ()
    #: The state a storage element integrates: ``p`` (momentum) for I, ``q`` (displacement) for C.
    state: str | None = None
    #: Whether the modulus of a two-port may depend on states and time (MTF, MGY).
    modulated: bool = False
    min_bonds: int = 1
    max_bonds: int | None = 1
    #: For a module type: its fixed ports with their dimensions (in ``ports`` order).
    module_ports: tuple[PortSpec, ...] = ()
    #: For a module type whose points make ports (RigidBody): what they are; they come first.
    points: PointsSpec | None = None

    # (cached: the analysis of a 10,000-bond chain asks these 100,000 times)
    @cached_property
    def is_junction(self) -> bool:
        return self.category == "junction"

    @cached_property
    def is_two_port(self) -> bool:
        return self.category == "two-port"

    @cached_property
    def is_module(self) -> bool:
        return self.category == "module"

    @cached_property
    def given_by_default(
        self,
    ) -> tuple[tuple[tuple[str, ...], ...], tuple[tuple[str, float | str | list[float | str]], ...]]:
        """What a document's element of this type gets without writing it: each group of
        parameters of which one is given (``choice``: resistance or conductance), in order, and
        each other parameter's default, ``(name, value)`` (``build_graph`` asks for every element)."""
        choices: dict[str, list[str]] = {}
        for spec in self.parameters:
            if spec.choice:
                choices.setdefault(spec.choice, []).append(spec.name)
        defaults = tuple(
            (spec.name, spec.default) for spec in self.parameters if spec.choice is None and spec.default is not None
        )
        return tuple(tuple(options) for options in choices.values()), defaults

    @cached_property
    def _parameters_by_name(self) -> dict[str, ParameterSpec]:
        return {p.name: p for p in reversed(self.parameters)}  # (the first of a name, as before)

    def parameter(self, name: str) -> ParameterSpec | None:
        """The parameter of that name, or None when the type has none (looked up in an index:
        the analysis of a 10,000-bond chain asks 16,000 times)."""
        return self._parameters_by_name.get(name)

    def known_parameter(self, name: str) -> ParameterSpec:
        """The parameter of a name taken from this type's own table (KeyError if it has none)."""
        spec = self.parameter(name)
        if spec is None:
            raise KeyError(f"{self.type} has no parameter {name!r}")
        return spec

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["ports"] = list(self.ports)
        d["parameters"] = [{**asdict(p), "variables": list(p.variables)} for p in self.parameters]
        d["module_ports"] = [asdict(p) for p in self.module_ports]
        return d


#: A Stop's coefficient of restitution when none is given (a hard ball on a hard floor is 0.5-0.9).
STOP_RESTITUTION = 0.5
_SOURCE_NOTE = "An expression of t and of any model variable, e.g. 0.0005*sin(pi*t)."
_MODULUS_PORTS = ("p1", "p2")

ELEMENT_TYPES: dict[str, ElementType] = {
    t.type: t
    for t in [
        ElementType(
            "Se",
            "Effort source",
            "source",
            "fixed-effort",
            "Imposes effort on its bond: the causal stroke is at the far end.",
            "A force, torque, voltage or pressure given as a function of time.",
            parameters=(ParameterSpec("effort", _SOURCE_NOTE, "effort", 0.0, kind="law"),),
        ),
        ElementType(
            "Sf",
            "Flow source",
            "source",
            "fixed-flow",
            "Imposes flow on its bond: the causal stroke is at the source.",
            "A velocity, angular velocity, current or volume flow given as a function of time.",
            parameters=(ParameterSpec("flow", _SOURCE_NOTE, "flow", 0.0, kind="law"),),
        ),
        ElementType(
            "Stop",
            "End stop",
            "source",
            "fixed-effort",
            "Imposes effort on its bond, as an effort source: 0 while free, the contact's while it rests.",
            "A limit of the displacement q of its 1-junction's flow (a gap, a floor, a joint's range): "
            "reaching it is an impact whose impulse reverses the velocity times the restitution e, "
            "conserving the momentum of the rest of the system; a rebound too small to resolve rests "
            "on the limit (its effort holds the velocity at 0) until the body is pulled away. "
            "State: displacement q, dq/dt = f.",
            parameters=(
                ParameterSpec(
                    "lower",
                    "Lower limit of q (a number or a parameter expression); leave it out for no limit below.",
                    "flow*time",
                ),
                ParameterSpec(
                    "upper",
                    "Upper limit of q (a number or a parameter expression); leave it out for no limit above.",
                    "flow*time",
                ),
                ParameterSpec(
                    "restitution",
                    "Coefficient of restitution e from 0 (the body stops on the limit) to 1 (it rebounds "
                    "at the speed it came: no energy lost).",
                    "-",
                    STOP_RESTITUTION,
                ),
            ),
            state="q",
        ),
        ElementType(
            "I",
            "Inertia",
            "storage",
            "preferred-integral",
            "Integral causality preferred: receives effort, returns flow f = p/I (stroke at the I).",
            "Mass, moment of inertia, inductance. State: momentum p, dp/dt = e.",
            parameters=(
                ParameterSpec("inertance", "Linear law f = p / I.", "effort*time/flow", 1.0, choice="law"),
                ParameterSpec(
                    "flow_law",
                    "Nonlinear law: flow as an expression of the momentum p.",
                    "flow",
                    kind="law",
                    variables=("p",),
                    choice="law",
                ),
            ),
            state="p",
        ),
        ElementType(
            "C",
            "Capacitor / spring",
            "storage",
            "preferred-integral",
            "Integral causality preferred: receives flow, returns effort (stroke at the far end).",
            "Spring, capacitor, tank. State: displacement q, dq/dt = f.",
            parameters=(
                ParameterSpec("compliance", "Linear law e = q / C.", "flow*time/effort", 1.0, choice="law"),
                ParameterSpec("stiffness", "Linear law e = K q.", "effort/(flow*time)", choice="law"),
                ParameterSpec(
                    "effort_law",
                    "Nonlinear law: effort as an expression of the displacement q and the flow f.",
                    "effort",
                    kind="law",
                    variables=("q", "f"),
                    choice="law",
                ),
            ),
            state="q",
        ),
        ElementType(
            "R",
            "Resistor / damper",
            "resistor",
            "indifferent",
            "Either causality: given flow returns effort, or given effort returns flow.",
            "Damper, bearing friction, electrical resistance. Dissipates power e*f.",
            parameters=(
                ParameterSpec("resistance", "Linear law e = R f.", "effort/flow", 1.0, choice="law"),
                ParameterSpec(
                    "effort_law",
                    "Nonlinear law: effort as an expression of the flow f (and other model variables).",
                    "effort",
                    kind="law",
                    variables=("f",),
                    choice="law",
                ),
                ParameterSpec(
                    "flow_law",
                    "Nonlinear law: flow as an expression of the effort e (and other model variables).",
                    "flow",
                    kind="law",
                    variables=("e",),
                    choice="law",
                ),
            ),
        ),
        ElementType(
            "TF",
            "Transformer",
            "two-port",
            "transformer",
            "One port receives effort, the other imposes it.",
            "Lever, pulley, gear, electrical transformer: e1 = m e2, f2 = m f1.",
            ports=_MODULUS_PORTS,
            parameters=(ParameterSpec("modulus", "Constant modulus m (an expression of parameters).", "-", 1.0),),
            min_bonds=2,
            max_bonds=2,
        ),
        ElementType(
            "MTF",
            "Modulated transformer",
            "two-port",
            "transformer",
            "One port receives effort, the other imposes it.",
            "A transformer whose modulus depends on states or time: e1 = m e2, f2 = m f1.",
            ports=_MODULUS_PORTS,
            parameters=(
                ParameterSpec("modulus", "Modulus m: an expression of any model variable.", "-", 1.0, kind="law"),
            ),
            modulated=True,
            min_bonds=2,
            max_bonds=2,
        ),
        ElementType(
            "GY",
            "Gyrator",
            "two-port",
            "gyrator",
            "Both ports receive effort, or both impose it.",
            "DC motor, gyroscope coupling: e1 = r f2, e2 = r f1.",
            ports=_MODULUS_PORTS,
            parameters=(
                ParameterSpec("modulus", "Constant modulus r (an expression of parameters).", "effort/flow", 1.0),
            ),
            min_bonds=2,
            max_bonds=2,
        ),
        ElementType(
            "MGY",
            "Modulated gyrator",
            "two-port",
            "gyrator",
            "Both ports receive effort, or both impose it.",
            "A gyrator whose modulus depends on states or time: e1 = r f2, e2 = r f1.",
            ports=_MODULUS_PORTS,
            parameters=(
                ParameterSpec(
                    "modulus", "Modulus r: an expression of any model variable.", "effort/flow", 1.0, kind="law"
                ),
            ),
            modulated=True,
            min_bonds=2,
            max_bonds=2,
        ),
        ElementType(
            "NCTF",
            "Non-conservative transformer",
            "two-port",
            "transformer",
            "As a transformer: one port receives effort, the other imposes it.",
            "Passes the motion on (f2 = m f1) but feeds back only a fraction of the effort "
            "(e1 = alpha m e2); an external source supplies the difference in power (paper Fig. 13).",
            ports=_MODULUS_PORTS,
            parameters=(
                ParameterSpec("modulus", "Flow ratio m.", "-", 1.0),
                ParameterSpec("alpha", "Fraction of the effort fed back to port p1.", "-", 1.0),
            ),
            min_bonds=2,
            max_bonds=2,
        ),
        ElementType(
            "0",
            "0-junction",
            "junction",
            "common-effort",
            "Exactly one bond brings the common effort; the flows sum to zero.",
            "Common effort (parallel connection): every bond has the same effort.",
            ports=(),
            min_bonds=1,
            max_bonds=None,
        ),
        ElementType(
            "1",
            "1-junction",
            "junction",
            "common-flow",
            "Exactly one bond brings the common flow; the efforts sum to zero.",
            "Common flow (series connection): every bond has the same flow.",
            ports=(),
            min_bonds=1,
            max_bonds=None,
        ),
    ]
}


def element_type(name: str) -> ElementType | None:
    """The primitive element type of that name, or None (also for a module type: see
    ``bondstudio.elements.modules.module_type``)."""
    return ELEMENT_TYPES.get(name)


def element_types() -> list[dict[str, Any]]:
    """The primitive element types as JSON data, in palette order (``GET /api/elements`` adds the
    module types, ``bondstudio.elements.modules.element_types``, after them)."""
    return [t.to_dict() for t in ELEMENT_TYPES.values()]


__all__ = [
    "ELEMENT_TYPES",
    "STOP_RESTITUTION",
    "ElementType",
    "ParameterSpec",
    "PointsSpec",
    "PortSpec",
    "element_type",
    "element_types",
]
