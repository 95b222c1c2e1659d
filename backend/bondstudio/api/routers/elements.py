"""``/api/elements``: the element library (types, ports, parameters, causality rules)."""

from __future__ import annotations

from fastapi import APIRouter

from bondstudio.api.http import StrictJSONRoute
from bondstudio.elements import modules as mechanics
from bondstudio.elements.types import ElementType, element_types

router = APIRouter(prefix="/api/elements", tags=["elements"], route_class=StrictJSONRoute)


@router.get("", response_model=list[ElementType], summary="List the element types")
def list_elements() -> list[dict]:
    """Every element type, in palette order: its ports, its parameters with units and defaults,
    and its causality rule; then the module types (category ``module``: RigidBody,
    CompliantJoint), with their ports' dimensions and, for a RigidBody, the points that make
    ports and the ones a new body starts with. The editor builds its palette and parameter forms
    from this."""
    return element_types() + mechanics.element_types()
