"""The fixtures of the API and security tests: an app on a real SQLite file in a temporary data
folder, with the fixture models. Each folder's conftest.py imports them (pytest finds fixtures
imported into a conftest)."""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import pytest
from api_helpers import FIXTURES, TEST_HOSTS, fixture_model
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import Settings


@pytest.fixture
def oscillator() -> dict:
    return copy.deepcopy(fixture_model())


@pytest.fixture
def models_dir(tmp_path) -> Path:
    folder = tmp_path / "models"
    folder.mkdir()
    shutil.copy(FIXTURES / "oscillator.json", folder / "oscillator.json")
    return folder


@pytest.fixture
def settings(tmp_path, models_dir) -> Settings:
    return Settings(
        data_dir=tmp_path / "data",
        models_dir=models_dir,
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
    )


@pytest.fixture
def client(settings):
    with TestClient(create_app(settings)) as c:
        yield c
