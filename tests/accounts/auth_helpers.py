"""A real server with accounts on, its accounts made with the CLI, and signed-in clients."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import httpx

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers
    sys.path.insert(0, str(API_TESTS))

from api_helpers import ServerProcess  # noqa: E402

PASSWORD = "correct horse battery"

#: Routes anyone may reach with accounts on (the contract of #19): the rest need a session.
OPEN_ROUTES = {
    ("GET", "/api/health"),
    ("POST", "/api/auth/login"),
    ("GET", "/api/auth/me"),
    ("POST", "/api/classes/join"),
    ("GET", "/api/shared/{token}"),
}


def cli_users(data_dir: Path, *args: str, password: str | None = None) -> subprocess.CompletedProcess:
    """``bondstudio users --data DIR ARGS`` as a user would run it (the password on stdin)."""
    exe = Path(sys.executable).with_name("bondstudio")
    return subprocess.run(
        [str(exe), "users", "--data", str(data_dir), *args, *(["--password-stdin"] if password is not None else [])],
        input=(password + "\n") if password is not None else None,
        capture_output=True,
        text=True,
        env={**os.environ, "BONDSTUDIO_DATABASE_URL": ""},
        timeout=60,
    )


def auth_server(tmp: Path, **env: str) -> ServerProcess:
    """A server with accounts on, on a SQLite file in ``tmp/data``, not yet started."""
    return ServerProcess(tmp / "data", env={"BONDSTUDIO_AUTH": "on", "BONDSTUDIO_DATABASE_URL": "", **env})


class Browser:
    """An httpx client that keeps cookies and echoes the CSRF token as the editor does."""

    def __init__(self, url: str):
        self.http = httpx.Client(base_url=url, timeout=30)

    @property
    def csrf(self) -> str | None:
        return self.http.cookies.get("bondstudio_csrf")

    def login(self, email: str, password: str = PASSWORD) -> httpx.Response:
        return self.http.post("/api/auth/login", json={"email": email, "password": password})

    def send(self, method: str, path: str, **kw) -> httpx.Response:
        headers = dict(kw.pop("headers", {}))
        if self.csrf and method in ("POST", "PUT", "PATCH", "DELETE"):
            headers.setdefault("X-CSRF-Token", self.csrf)
        return self.http.request(method, path, headers=headers, **kw)

    def close(self) -> None:
        self.http.close()


def filled(path: str) -> str:
    """A route's path with every parameter given a value ("x", or 1 for a number)."""
    return re.sub(r"\{[^}]+\}", "x", path).replace("/revisions/x", "/revisions/1")


def teacher_with_model(url: str, email: str, model: dict, name: str) -> Browser:
    """``email`` signed in, with ``model`` saved as ``name`` (its id as ``model_id``)."""
    browser = Browser(url)
    assert browser.login(email).status_code == 200
    made = browser.send("POST", "/api/models", json={"model": model, "name": name})
    assert made.status_code == 201, made.text
    browser.model_id = made.json()["id"]  # type: ignore[attr-defined]
    return browser


def new_link(teacher: Browser) -> dict:
    """A new share link of the teacher's model (its token included: shown once)."""
    r = teacher.send("POST", f"/api/models/{teacher.model_id}/shares", json={})  # type: ignore[attr-defined]
    assert r.status_code == 201, r.text
    return r.json()
