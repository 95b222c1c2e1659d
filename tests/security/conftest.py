"""Fixtures of the security tests: the app on a real SQLite file, as the API tests have it.

These tests play a hostile or careless user: script in every text field, documents that expand
without end, numbers past float range, sockets left open. Each asserts the clean answer (escaped
text, a 4xx naming the field, a refusal over a cap) that keeps a shared server safe.
"""

from __future__ import annotations

import copy
import json
import shutil
import sys
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import Settings

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers (assert_problem, fixture models)
    sys.path.insert(0, str(API_TESTS))

from api_helpers import FIXTURES, TEST_HOSTS, fixture_model  # noqa: E402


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


def load_json(path: Path) -> dict:
    return json.loads(Path(path).read_text())
