"""Helpers of the viewer tests (a module of its own: ``conftest`` is ambiguous across test folders)."""

from __future__ import annotations

import json
import socket
import threading
import time

import uvicorn

from bondstudio.api import create_app
from bondstudio.settings import REPO_ROOT, Settings

MODELS = REPO_ROOT / "models"


def model(name: str = "string_tube_unlike") -> dict:
    return json.loads((MODELS / f"{name}.json").read_text())


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveServer:
    """The app in a uvicorn server on a thread of this process (lifespan and all)."""

    def __init__(self, settings: Settings):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.ws_url = f"ws://127.0.0.1:{self.port}"
        self.app = create_app(settings)
        config = uvicorn.Config(self.app, host="127.0.0.1", port=self.port, log_level="warning", lifespan="on")
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def __enter__(self) -> LiveServer:
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("the app did not start")
            time.sleep(0.02)
        return self

    def __exit__(self, *exc) -> None:
        self.server.should_exit = True
        self.thread.join(10)

    @property
    def viewer(self):
        return self.app.state.services.viewer
