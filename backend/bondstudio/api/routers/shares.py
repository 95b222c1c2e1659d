"""Share links: ``/api/models/{id}/shares`` (the model's owner makes, lists and revokes them) and
``GET /api/shared/{token}`` (anyone holding a link reads the model, read-only, signed in or not).

The link itself is a capability (``accounts/shares.py``): only its SHA-256 is stored, it can be
revoked and can expire. Reading by token is limited per client address
(:data:`~bondstudio.services.container.SHARED_READS_PER_MINUTE`, 429 with ``Retry-After``).
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Annotated

from fastapi import APIRouter, Depends, Path, Request, status

from bondstudio.accounts import shares
from bondstudio.api.deps import CurrentUserDep, ServicesDep, StoreDep, allow_shared_read
from bondstudio.api.errors import ERROR_RESPONSES, ErrorBody
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.routers.models import model_out, writable
from bondstudio.api.schemas import SavedModelOut
from bondstudio.api.schemas_shares import ShareCreate, ShareInfo, ShareOut
from bondstudio.api.share_pass import open_shared_model

_ERRORS: dict[int | str, dict] = {
    **{k: ERROR_RESPONSES[k] for k in (404, 409, 422)},
    401: {"model": ErrorBody, "description": "Accounts are on and nobody is signed in"},
    403: {
        "model": ErrorBody,
        "description": "The model is another account's (not-owner), or the CSRF token is missing",
    },
}

#: The owner's routes (behind the sign-in gate when accounts are on).
router = APIRouter(prefix="/api/models", tags=["shares"], route_class=StrictJSONRoute, responses=_ERRORS)

#: Reading by token: open to anyone holding a link (no sign-in).
public_router = APIRouter(prefix="/api/shared", tags=["shares"], route_class=StrictJSONRoute)

Token = Annotated[str, Path(min_length=1, max_length=200, description="The link's token (after #shared=).")]


def _info(share: shares.Share) -> dict:
    return {**asdict(share), "state": share.state()}


@router.post(
    "/{model_id}/shares",
    response_model=ShareOut,
    status_code=status.HTTP_201_CREATED,
    summary="Make a share link",
)
def create_share(model_id: str, body: ShareCreate, request: Request, store: StoreDep, user: CurrentUserDep) -> dict:
    """A read-only link to the model (its latest revision, or ``revision``), expiring after
    ``expires_in_days`` or never. The token is in this answer only: the server keeps its SHA-256.
    The model's owner only."""
    model = writable(store, model_id, user)
    share, token = shares.create_share(
        store.tables, model, user, revision=body.revision, expires_in_days=body.expires_in_days
    )
    url = str(request.base_url).rstrip("/") + "/#shared=" + token
    return {**_info(share), "token": token, "url": url}


@router.get("/{model_id}/shares", response_model=list[ShareInfo], summary="List a model's share links")
def list_shares(model_id: str, store: StoreDep, user: CurrentUserDep) -> list[dict]:
    """Every link of the model, newest first, revoked and expired ones too (never their tokens).
    The model's owner only."""
    writable(store, model_id, user, include_deleted=True)
    return [_info(s) for s in shares.list_shares(store.tables, model_id)]


@router.delete("/{model_id}/shares/{share_id}", response_model=ShareInfo, summary="Revoke a share link")
def revoke_share(model_id: str, share_id: str, store: StoreDep, services: ServicesDep, user: CurrentUserDep) -> dict:
    """The link stops working at once (opening it is 404 ``share-link-gone``, and so is any
    request on its pass; sockets opened with it close). The model's owner only."""
    writable(store, model_id, user, include_deleted=True)
    share = shares.revoke_share(store.tables, model_id, share_id)
    services.broker.publish(shares.SHARES_ENDED, {"share": share.id})
    return _info(share)


@public_router.get(
    "/{token}",
    response_model=SavedModelOut,
    response_model_exclude_none=True,
    summary="Open a shared model",
    responses={
        404: {
            "model": ErrorBody,
            "description": "No such link (not-found), or it was revoked or expired (share-link-gone)",
        },
        429: {"model": ErrorBody, "description": "Too many links opened from this address (see Retry-After)"},
    },
    dependencies=[Depends(allow_shared_read)],
)
def open_shared(token: Token, store: StoreDep) -> dict:
    """The model a share link opens, read-only: its latest revision, or the one the link is pinned
    to. Needs no account. A revoked or expired link is 404 ``share-link-gone`` saying which."""
    share, model = open_shared_model(store, token)
    return model_out(model, store.revision(model.id, share.revision))
