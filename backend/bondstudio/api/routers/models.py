"""``/api/models``: saved models. Every save is a new revision; deleting moves to the trash."""

from __future__ import annotations

import json
from dataclasses import asdict

from fastapi import APIRouter, Query, status

from bondstudio.api.deps import SettingsDep, StoreDep
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import CreateModel, RevisionInfo, SavedModelInfo, SavedModelOut, SaveModel
from bondstudio.model import parse_document
from bondstudio.settings import Settings
from bondstudio.store import Revision, SavedModel

router = APIRouter(
    prefix="/api/models", tags=["models"], route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (404, 409, 413, 422)},
)

def _out(model: SavedModel, rev: Revision) -> dict:
    # Stored documents are migrated on the way out, so an old revision opens as the current version.
    document = parse_document(rev.document)
    return {**asdict(model), "opened_revision": rev.number, "message": rev.message, "document": document}


def _revision_info(rev: Revision) -> dict:
    return {"number": rev.number, "created_at": rev.created_at, "message": rev.message,
            "size": rev.size, "sha256": rev.sha256}


def _check_size(doc_json: dict, settings: Settings) -> None:
    size = len(json.dumps(doc_json, separators=(",", ":"), ensure_ascii=False).encode())
    if size > settings.max_document_bytes:
        raise ApiError.one(413, "too-large", f"the document is {size} bytes, more than the limit of "
                           f"{settings.max_document_bytes}", field="model",
                           hint="raise BONDSTUDIO_MAX_DOCUMENT_BYTES")


@router.get("", response_model=list[SavedModelInfo], summary="List saved models")
def list_models(
    store: StoreDep,
    deleted: bool = Query(False, description="List the trash instead."),
) -> list[dict]:
    """Saved models, latest change first (or the models in the trash)."""
    return [asdict(m) for m in store.list(deleted=deleted)]


@router.post("", response_model=SavedModelOut, status_code=status.HTTP_201_CREATED,
             response_model_exclude_none=True, summary="Save a new model")
def create_model(body: CreateModel, store: StoreDep, settings: SettingsDep) -> dict:
    """Validate the document and save it as revision 1 of a new model."""
    doc = read_model(body.model, settings).to_json_dict()
    _check_size(doc, settings)
    model, rev = store.create(body.name or doc["name"], doc, body.message)
    return _out(model, rev)


@router.get("/{model_id}", response_model=SavedModelOut, response_model_exclude_none=True,
            summary="Open a saved model")
def open_model(model_id: str, store: StoreDep) -> dict:
    """The latest revision of a saved model (404 when it is unknown or in the trash)."""
    model = store.get(model_id)
    return _out(model, store.revision(model_id))


@router.put("/{model_id}", response_model=SavedModelOut, response_model_exclude_none=True,
            summary="Save a new revision")
def save_model(model_id: str, body: SaveModel, store: StoreDep, settings: SettingsDep) -> dict:
    """Save the document as the next revision; earlier revisions stay as they were."""
    doc = read_model(body.model, settings).to_json_dict()
    _check_size(doc, settings)
    model, rev = store.save(model_id, doc, body.message, name=body.name, base_revision=body.base_revision)
    return _out(model, rev)


@router.delete("/{model_id}", response_model=SavedModelInfo, summary="Move a model to the trash")
def delete_model(model_id: str, store: StoreDep, settings: SettingsDep) -> dict:
    """Soft delete: the model leaves the list and can be restored for ``BONDSTUDIO_TRASH_DAYS`` days."""
    deleted = store.delete(model_id)
    store.purge_trash(settings.trash_days)  # a server that runs for months still empties its trash
    return asdict(deleted)


@router.post("/{model_id}/restore", response_model=SavedModelInfo, summary="Restore a model from the trash")
def restore_model(model_id: str, store: StoreDep) -> dict:
    return asdict(store.restore(model_id))


@router.get("/{model_id}/revisions", response_model=list[RevisionInfo], summary="List a model's revisions")
def list_revisions(model_id: str, store: StoreDep) -> list[dict]:
    """Every revision, oldest first (also of a model in the trash)."""
    return [_revision_info(r) for r in store.revisions(model_id)]


@router.get("/{model_id}/revisions/{number}", response_model=SavedModelOut,
            response_model_exclude_none=True, summary="Open one revision")
def open_revision(model_id: str, number: int, store: StoreDep) -> dict:
    """Any revision of a saved model, by number (also of a model in the trash)."""
    model = store.get(model_id, include_deleted=True)
    return _out(model, store.revision(model_id, number))
