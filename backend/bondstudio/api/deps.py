"""What the routers depend on, as ``Annotated`` aliases: settings, store, library, limits."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends
from starlette.requests import HTTPConnection

from bondstudio.services.container import Services
from bondstudio.settings import Settings
from bondstudio.store import ModelStore
from bondstudio.store.library import ModelLibrary


def get_services(conn: HTTPConnection) -> Services:
    return conn.app.state.services


def get_settings(conn: HTTPConnection) -> Settings:
    return conn.app.state.services.settings


def get_store(conn: HTTPConnection) -> ModelStore:
    return conn.app.state.services.store


def get_library(conn: HTTPConnection) -> ModelLibrary:
    return conn.app.state.services.library


def client_address(conn: HTTPConnection) -> str:
    """The address a request came from (a proxy in front makes every client one address)."""
    return conn.client.host if conn.client else "unknown"


def allow_save(conn: HTTPConnection) -> None:
    """Dependency of the routes that save: one token of the client's save bucket, or 429."""
    conn.app.state.services.save_rate.take(client_address(conn))


ServicesDep = Annotated[Services, Depends(get_services)]
SettingsDep = Annotated[Settings, Depends(get_settings)]
StoreDep = Annotated[ModelStore, Depends(get_store)]
LibraryDep = Annotated[ModelLibrary, Depends(get_library)]
