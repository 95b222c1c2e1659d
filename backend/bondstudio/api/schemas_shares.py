"""Request and answer models of share links (part of the wire schema): ``/api/models/{id}/shares``."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.accounts.shares import MAX_EXPIRY_DAYS
from bondstudio.store.base import MAX_REVISION


class ShareCreate(BaseModel):
    """A new share link: read-only, to the latest revision or one pinned, expiring or not."""

    model_config = ConfigDict(extra="forbid")

    revision: int | None = Field(
        default=None, ge=1, le=MAX_REVISION, description="Pin the link to this revision (left out: always the latest)."
    )
    expires_in_days: int | None = Field(
        default=None, ge=1, le=MAX_EXPIRY_DAYS, description="Days until the link stops working (left out: never)."
    )


class ShareInfo(BaseModel):
    """A share link as its model's owner sees it listed (never its token)."""

    id: str
    model_id: str
    revision: int | None = Field(description="The revision it opens; null: the latest, whenever it is opened.")
    created_at: str
    expires_at: str | None = Field(description="When it stops working (null: never).")
    revoked_at: str | None = Field(description="When its owner revoked it (null: not revoked).")
    state: Literal["open", "revoked", "expired"]


class ShareOut(ShareInfo):
    """A share link just made, with its token: shown this once (the server keeps only its SHA-256)."""

    token: str = Field(description="The capability: whoever holds it may read the model, nothing more.")
    url: str = Field(description="The editor's link that opens the model read-only (#shared=TOKEN).")
