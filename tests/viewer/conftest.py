"""Fixtures of the viewer tests: the whole app served by uvicorn on 127.0.0.1, viser included."""

from __future__ import annotations

import sys
from pathlib import Path

import httpx
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from viewer_helpers import MODELS, LiveServer  # noqa: E402

from bondstudio.settings import Settings  # noqa: E402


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
