"""``/api/modules``: what is inside a module instance (its inner graph), for the editor to open.

A module element (``RigidBody``, ``CompliantJoint`` or a user submodel of type ``module``) is
expanded by ``model.flatten`` into its submodel, whose names get the instance's prefix
(``link1__M``) and whose vector bonds are split into components (``link1__bM_x``). This answer is
the submodel as the instance makes it, in its own names, with the causal strokes and the
diagnostics of the whole model's analysis mapped back onto it.
"""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field

from bondstudio.api.deps import ServicesDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, problems_from_diagnostics
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import Diagnostic, ModelIn, Stroke
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument
from bondstudio.model.document import Bond, Element, Identifier, Observer, Output, Parameter
from bondstudio.pipeline.analysis import Analysis
from bondstudio.pipeline.flatten import ModuleInstance, instance_submodel
from bondstudio.services.running import analyzed, run_heavy
from bondstudio.settings import Settings

router = APIRouter(
    prefix="/api/modules",
    tags=["modules"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)


class InnerRequest(BaseModel):
    """Which module instance of a model to open."""

    model_config = ConfigDict(extra="forbid")

    model: ModelIn
    element: Identifier = Field(description="Id of a module element of the model, e.g. 'link1'.")
    path: list[Identifier] = Field(
        default_factory=list,
        max_length=8,
        description="To open a module nested inside it: the ids of the instances on the way in, outermost first.",
    )


class InnerPort(BaseModel):
    """A port of the instance: the inner element (and its port) an outer bond attaches to."""

    name: str
    element: str = Field(description="The inner element the port is, e.g. 'P_O2'.")
    port: str | None = Field(default=None, description="The inner element's port, for a two-port (e.g. 'p1').")
    dimension: int
    bonds: list[str] = Field(description="The outer bonds attached at this port.")


class InnerResponse(BaseModel):
    """The inner graph of a module instance, in its own names."""

    element: str = Field(description="The instance opened.")
    path: list[str] = Field(description="The instances from the model down to this one, outermost first.")
    type: str = Field(description="RigidBody, CompliantJoint, or 'module' for a user submodel.")
    module: str | None = Field(
        default=None, description="For type 'module': the name of the submodel in the model's modules."
    )
    prefix: str = Field(
        description="What the flattened model puts before the inner names (series 'link1__M_x.p', "
        "parameters 'link1__m')."
    )
    description: str = ""
    parameters: dict[str, Parameter] = Field(description="The submodel's parameters, with the instance's values.")
    elements: list[Element]
    bonds: list[Bond] = Field(
        description="Inner bonds, with their dimensions; an end may name one component of a vector junction ('w_z')."
    )
    ports: list[InnerPort]
    observers: list[Observer] = Field(default_factory=list)
    outputs: dict[str, Output] = Field(default_factory=dict)
    analysed: bool = Field(
        description="True when the whole model's causality could be assigned (then 'causality' is complete)."
    )
    causality: dict[str, Stroke] = Field(
        description="Inner bond id -> the end bearing the causal stroke, where the analysis placed one (a vector bond "
        "when its components agree)."
    )
    storage: dict[str, Literal["integral", "derivative"]] = Field(
        default_factory=dict, description="Inner storage element -> its causality (when its components agree)."
    )
    diagnostics: list[Diagnostic] = Field(
        description="The analysis's diagnostics that name something inside, their elements and bonds in inner ids."
    )


def _inner_id(name: str, prefix: str, ids: set[str]) -> str | None:
    """The inner id a flattened name comes from (``link1__M_x`` -> ``M``), or None when outside."""
    if not name.startswith(prefix):
        return None
    rest = name[len(prefix) :]
    head = rest.split("__", 1)[0]  # a nested instance, or a part of an expanded two-port (rot_O1__xy)
    if head in ids:
        return head
    base = head.rpartition("_")[0]  # a component of a vector element or bond (M_x, bM_x)
    return base if base in ids else None


def _agreeing(values: list[Any]) -> Any:
    return values[0] if values and all(v == values[0] for v in values) else None


def _inner(instance: ModuleInstance, analysis: Analysis) -> dict[str, Any]:
    sub, prefix = instance.submodel, instance.prefix
    element_ids = {e.id for e in sub.elements}
    ids = element_ids | {b.id for b in sub.bonds}
    flat_causality = analysis.causality
    causality = {b.id: flat_causality[prefix + b.id] for b in sub.bonds if prefix + b.id in flat_causality}
    by_element: dict[str, list[str]] = {}
    for flat_id, kind in analysis.causal.storage.items() if analysis.causal else []:
        inner = _inner_id(flat_id, prefix, element_ids)
        if inner is not None:
            by_element.setdefault(inner, []).append(kind)
    storage = {k: v for k, kinds in by_element.items() if (v := _agreeing(kinds)) is not None}
    diagnostics = []
    for d in analysis.diagnostics:
        elements = [i for e in d.elements if (i := _inner_id(e, prefix, ids)) is not None]
        bonds = [i for b in d.bonds if (i := _inner_id(b, prefix, ids)) is not None]
        if elements or bonds:
            diagnostics.append(
                {**d.to_dict(), "elements": list(dict.fromkeys(elements)), "bonds": list(dict.fromkeys(bonds))}
            )
    iid = instance.path[-1]
    ports = []
    for name, port in sub.ports.items():
        attached = [
            b["id"]
            for b in instance.outer_bonds
            if (b["from"] == iid and b.get("from_port") == name) or (b["to"] == iid and b.get("to_port") == name)
        ]
        ports.append(
            {"name": name, "element": port.element, "port": port.port, "dimension": port.dimension, "bonds": attached}
        )
    return {
        "element": iid,
        "path": instance.path,
        "type": instance.element["type"],
        "module": instance.element.get("module"),
        "prefix": prefix,
        "description": sub.description,
        "parameters": sub.parameters,
        "elements": sub.elements,
        "bonds": sub.bonds,
        "ports": ports,
        "observers": sub.observers,
        "outputs": sub.outputs,
        "analysed": analysis.causal is not None and analysis.causal.ok,
        "causality": causality,
        "storage": storage,
        "diagnostics": diagnostics,
    }


def _request_field(field: str | None, path: list[str], doc: ModelDocument) -> str | None:
    """A diagnostic's field as a field of the request: ``path[0]`` is ``element``; a field of the
    instance's own data (``parameters.mass``) is placed at the element in the model."""
    if field is None:
        return None
    if field.startswith("path["):
        i = int(field[5 : field.index("]")])
        return "element" if i == 0 else f"path[{i - 1}]"
    if len(path) == 1:
        index = next((i for i, e in enumerate(doc.elements) if e.id == path[0]), None)
        if index is not None:
            return f"model.elements[{index}].{field}"
    return f"model.{field}"


@router.post("/inner", response_model=InnerResponse, summary="Open a module instance")
async def module_inner(body: InnerRequest, request: Request, services: ServicesDep) -> dict:
    """The inner graph of a module element of the model: the submodel the instance expands to
    (elements, bonds with their dimensions, ports and the inner elements they are, parameters
    with the instance's values, observers, outputs), with the causal strokes, storage causality
    and diagnostics of the whole model's analysis mapped back onto inner ids.

    A vector bond's stroke is given when its components agree. An element that does not exist,
    is not a module, or whose module cannot be built (a missing mass, an unknown submodel)
    answers 422 naming it.
    """
    return await run_heavy(request.is_disconnected, services, _module_inner, body, services.settings)


def _module_inner(body: InnerRequest, settings: Settings) -> dict:
    doc = read_model(body.model, settings)
    path = [body.element, *body.path]
    try:
        instance = instance_submodel(doc, path)
    except ModelError as exc:
        problems = problems_from_diagnostics(exc.diagnostics)
        for p in problems:
            p.field = _request_field(p.field, path, doc)
            if not p.elements:
                p.elements = [path[-1]]
        raise ApiError(422, problems) from None
    return _inner(instance, analyzed(doc, seconds=settings.analysis_budget))
