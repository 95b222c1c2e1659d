"""``/api/models``: saved models. Every save is a new revision; deleting moves to the trash.

Limits: saves per client address (``BONDSTUDIO_SAVES_PER_MINUTE``, 429 with ``Retry-After``), the
bytes of the whole store (``BONDSTUDIO_MAX_STORE_BYTES``, 507; a full disk is 507 too) and pages
of at most :data:`MAX_PAGE` models in a listing (the total is in ``X-Total-Count``).

Who may do what is ``accounts/policy.py``'s: a listing shows the user's own models (everyone's
with accounts off); opening needs the right to read (a stranger gets the 404 of an unknown id,
also for a model in the trash), saving, renaming, deleting and restoring the right to write (403
``not-owner`` to someone who may only read). A new model belongs to whoever saved it.
"""

from __future__ import annotations

import json
import logging
from dataclasses import asdict
from typing import Annotated

from fastapi import APIRouter, Depends, Path, Query, Response, status

from bondstudio.accounts import policy
from bondstudio.accounts.identity import User
from bondstudio.api.deps import CurrentUserDep, SettingsDep, StoreDep, allow_save
from bondstudio.api.documents import read_model
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, ErrorBody
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas import CreateModel, RenameModel, RevisionInfo, SavedModelInfo, SavedModelOut, SaveModel
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument, parse_document
from bondstudio.model.sketch import MAX_SKETCH_BONDS, MAX_SKETCH_ELEMENTS, graph_sketch
from bondstudio.settings import Settings
from bondstudio.store import Deleted, ModelStore, Revision, SavedModel
from bondstudio.store.sqlite import MAX_REVISION

log = logging.getLogger("bondstudio.api")

router = APIRouter(
    prefix="/api/models",
    tags=["models"],
    route_class=StrictJSONRoute,
    responses={
        **{k: ERROR_RESPONSES[k] for k in (404, 409, 413, 422)},
        401: {"model": ErrorBody, "description": "Accounts are on and nobody is signed in"},
        403: {
            "model": ErrorBody,
            "description": "The model is another account's (not-owner), or the CSRF token is missing",
        },
    },
)

#: A listing's page: 100 models unless asked, at most 500 (a page of 500 is about 100 kB).
PAGE = 100
MAX_PAGE = 500

#: The answers of a route that saves, besides the router's.
SAVE_RESPONSES: dict[int | str, dict] = {
    429: {"model": ErrorBody, "description": "Too many saves from this address (see Retry-After)"},
    507: {"model": ErrorBody, "description": "The store is full: its disk, or its quota"},
}

SaveAllowed = Depends(allow_save)
RevisionNumber = Annotated[int, Path(ge=1, le=MAX_REVISION, description="A revision number (the first is 1).")]


def model_out(model: SavedModel, rev: Revision) -> dict:
    """A saved model with one revision's document, under the model's name: a rename adds no
    revision, so every revision opens under the name the model has now, and the answer to a save
    (``POST``, ``PUT``) names its document as ``GET`` then does, also when the request's ``name``
    is not the document's own."""
    # Stored documents are migrated on the way out, so an old revision opens as the current version.
    assert rev.document is not None  # only listings leave it out; create, save and revision() carry it
    document = _opened(rev.document).model_copy(update={"name": model.name})
    return {**asdict(model), "opened_revision": rev.number, "message": rev.message, "document": document}


def _opened(stored: dict) -> ModelDocument:
    """A stored document as the current version. One saved before the integrator had to be a
    registered one (the editor's method field was free text) opens with the default integrator
    instead of not opening at all; the stored revision itself is left as it was."""
    try:
        return parse_document(stored)
    except ModelError as exc:
        if not any((d.field or "").startswith("simulation.method") for d in exc.diagnostics):
            raise
        method = (stored.get("simulation") or {}).get("method")
        log.warning("a saved model names the unknown integrator %r: opened with LSODA", str(method)[:40])
        return parse_document({**stored, "simulation": {**stored["simulation"], "method": "LSODA"}})


def readable(store: ModelStore, model_id: str, user: User, *, include_deleted: bool = False) -> SavedModel:
    """The model, if ``user`` may read it; a stranger gets the 404 of an unknown id (even for a
    model in the trash: that it is there is not theirs to know)."""
    model = store.get(model_id, include_deleted=True)
    policy.require_read(store.tables, model, user)
    if model.deleted_at and not include_deleted:
        store.get(model_id)  # raises Deleted, with its hint
    return model


def writable(store: ModelStore, model_id: str, user: User, *, include_deleted: bool = False) -> SavedModel:
    """The model, if ``user`` may change it: 404 to a stranger, 403 ``not-owner`` to a reader.
    (The owner never changes, so the check holds for the write that follows.)"""
    model = store.get(model_id, include_deleted=True)
    policy.require_write(store.tables, model, user)
    if model.deleted_at and not include_deleted:
        raise Deleted(
            f"model {model_id!r} is in the trash",
            field="model_id",
            hint=f"restore it with POST /api/models/{model_id}/restore",
        )
    return model


def _revision_info(rev: Revision) -> dict:
    return {
        "number": rev.number,
        "created_at": rev.created_at,
        "message": rev.message,
        "size": rev.size,
        "sha256": rev.sha256,
    }


def _check_size(doc_json: dict, settings: Settings) -> None:
    size = len(json.dumps(doc_json, separators=(",", ":"), ensure_ascii=False).encode())
    if size > settings.max_document_bytes:
        raise ApiError.one(
            413,
            "too-large",
            f"the document is {size} bytes, more than the limit of {settings.max_document_bytes}",
            field="model",
            hint="raise BONDSTUDIO_MAX_DOCUMENT_BYTES",
        )


@router.get("", response_model=list[SavedModelInfo], summary="List saved models")
def list_models(
    store: StoreDep,
    user: CurrentUserDep,
    response: Response,
    deleted: bool = Query(False, description="List the trash instead."),
    limit: int = Query(PAGE, ge=1, le=MAX_PAGE, description="Models in this page."),
    offset: int = Query(0, ge=0, le=MAX_REVISION, description="Models to skip (the page starts after them)."),
    sketches: bool = Query(False, description="Give each model's sketch: a small picture of its graph, no text."),
) -> list[dict]:
    """Saved models, latest change first (or the models in the trash), a page at a time; the
    ``X-Total-Count`` header says how many there are in all. With ``sketches``, each comes with
    where its elements sit and which bonds join them (at most 80 and 120: about 1 kB a model).
    With accounts on, only the user's own models (an admin's, and those of no one)."""
    owner, unowned = policy.listing_owner(user)
    response.headers["X-Total-Count"] = str(store.count(deleted=deleted, owner=owner, unowned=unowned))
    listed = store.list(deleted=deleted, limit=limit, offset=offset, owner=owner, unowned=unowned)
    models = [asdict(m) for m in listed]
    if sketches:
        outlines = store.outlines([m["id"] for m in models], max(MAX_SKETCH_ELEMENTS, MAX_SKETCH_BONDS) + 1)
        for m in models:
            m["sketch"] = graph_sketch(outlines.get(m["id"], {}))
    return models


@router.post(
    "",
    response_model=SavedModelOut,
    status_code=status.HTTP_201_CREATED,
    responses=SAVE_RESPONSES,
    response_model_exclude_none=True,
    summary="Save a new model",
    dependencies=[SaveAllowed],
)
def create_model(body: CreateModel, store: StoreDep, settings: SettingsDep, user: CurrentUserDep) -> dict:
    """Validate the document and save it as revision 1 of a new model, owned by the user (no
    one's with accounts off). Taking a copy of a model one may only read is this, with its document."""
    doc = read_model(body.model, settings).to_json_dict()
    _check_size(doc, settings)
    model, rev = store.create(body.name or doc["name"], doc, body.message, owner=None if user.local else user.id)
    return model_out(model, rev)


@router.get("/{model_id}", response_model=SavedModelOut, response_model_exclude_none=True, summary="Open a saved model")
def open_model(model_id: str, store: StoreDep, user: CurrentUserDep) -> dict:
    """The latest revision of a saved model (404 when it is unknown or in the trash, or not the user's to read)."""
    model = readable(store, model_id, user)
    return model_out(model, store.revision(model_id))


@router.put(
    "/{model_id}",
    response_model=SavedModelOut,
    response_model_exclude_none=True,
    summary="Save a new revision",
    responses=SAVE_RESPONSES,
    dependencies=[SaveAllowed],
)
def save_model(model_id: str, body: SaveModel, store: StoreDep, settings: SettingsDep, user: CurrentUserDep) -> dict:
    """Save the document as the next revision; earlier revisions stay as they were. Its owner only."""
    writable(store, model_id, user)
    doc = read_model(body.model, settings).to_json_dict()
    _check_size(doc, settings)
    model, rev = store.save(model_id, doc, body.message, name=body.name, base_revision=body.base_revision)
    return model_out(model, rev)


@router.patch("/{model_id}", response_model=SavedModelInfo, summary="Rename a saved model")
def rename_model(model_id: str, body: RenameModel, store: StoreDep, user: CurrentUserDep) -> dict:
    """Give the model a new name; no revision is added (every revision opens under the new name). Its owner only."""
    writable(store, model_id, user)
    return asdict(store.rename(model_id, body.name))


@router.delete("/{model_id}", response_model=SavedModelInfo, summary="Move a model to the trash")
def delete_model(model_id: str, store: StoreDep, settings: SettingsDep, user: CurrentUserDep) -> dict:
    """Soft delete: the model leaves the list and can be restored for ``BONDSTUDIO_TRASH_DAYS`` days. Its owner only."""
    writable(store, model_id, user)
    deleted = store.delete(model_id)
    store.purge_trash(settings.trash_days)  # a server that runs for months still empties its trash
    return asdict(deleted)


@router.post("/{model_id}/restore", response_model=SavedModelInfo, summary="Restore a model from the trash")
def restore_model(model_id: str, store: StoreDep, user: CurrentUserDep) -> dict:
    """Take the model out of the trash. Its owner only."""
    writable(store, model_id, user, include_deleted=True)
    return asdict(store.restore(model_id))


@router.get("/{model_id}/revisions", response_model=list[RevisionInfo], summary="List a model's revisions")
def list_revisions(model_id: str, store: StoreDep, user: CurrentUserDep) -> list[dict]:
    """Every revision, oldest first (also of a model in the trash)."""
    readable(store, model_id, user, include_deleted=True)
    return [_revision_info(r) for r in store.revisions(model_id)]


@router.get(
    "/{model_id}/revisions/{number}",
    response_model=SavedModelOut,
    response_model_exclude_none=True,
    summary="Open one revision",
)
def open_revision(model_id: str, number: RevisionNumber, store: StoreDep, user: CurrentUserDep) -> dict:
    """Any revision of a saved model, by number (also of a model in the trash)."""
    model = readable(store, model_id, user, include_deleted=True)
    return model_out(model, store.revision(model_id, number))
