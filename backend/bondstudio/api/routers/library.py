"""``/api/library``: the models shipped in ``models/`` (the paper's models, classroom demos)."""

from __future__ import annotations

from dataclasses import asdict

from fastapi import APIRouter

from bondstudio.api.deps import LibraryDep
from bondstudio.api.errors import ERROR_RESPONSES
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import LibraryEntry
from bondstudio.model import ModelDocument

router = APIRouter(
    prefix="/api/library", tags=["library"], route_class=StrictJSONRoute, responses={404: ERROR_RESPONSES[404]}
)


@router.get("", response_model=list[LibraryEntry], summary="List the library models")
def list_library(library: LibraryDep) -> list[dict]:
    """The models of the library, sorted by name."""
    return [asdict(m) for m in library.list()]


@router.get("/{name}", response_model=ModelDocument, response_model_exclude_none=True, summary="Open a library model")
def open_library_model(name: str, library: LibraryDep) -> ModelDocument:
    """The model document of a library model, by name (as listed)."""
    return library.get(name)
