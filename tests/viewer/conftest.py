"""Fixtures of the viewer tests: the whole app served by uvicorn on 127.0.0.1, viser included."""

from __future__ import annotations

import socket
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest
import uvicorn

sys.path.insert(0, str(Path(__file__).parent))

from bondstudio.api import create_app  # noqa: E402
from bondstudio.settings import Settings  # noqa: E402

from viewer_helpers import MODELS  # noqa: E402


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

    def __enter__(self) -> "LiveServer":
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
        return self.app.state.viewer


@pytest.fixture(scope="module")
def live(tmp_path_factory, monkeypatch_module):
    monkeypatch_module.delenv("BONDSTUDIO_VIEWER", raising=False)
    tmp = tmp_path_factory.mktemp("viewer")
    settings = Settings(data_dir=tmp / "data", models_dir=MODELS, frontend_dir=tmp / "no-frontend")
    with LiveServer(settings) as server:
        yield server


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


@pytest.fixture(scope="module")
def http(live):
    with httpx.Client(base_url=live.url, timeout=30) as client:
        yield client
